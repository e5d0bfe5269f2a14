find_package(CLI11 REQUIRED)
add_executable(stiction-analyze stiction_analyze_main.cpp)
target_link_libraries(stiction-analyze PRIVATE stiction::daemon CLI11::CLI11)
stiction_warnings(stiction-analyze)
