add_subdirectory(analyze)  # stiction-analyze
if(STICTION_BENCHMARKS)
  add_subdirectory(bench)
endif()
