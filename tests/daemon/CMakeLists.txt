add_subdirectory(rt)
add_subdirectory(ctl)
