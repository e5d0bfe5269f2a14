# stiction_common: the vocabulary every layer may use (ParamIssue, Interval, FixedRing,
# numeric helpers, the monotonic clock, limits, build information). It depends
# on the standard library only.
configure_file(build_info.hpp.in ${PROJECT_BINARY_DIR}/generated/common/build_info.hpp @ONLY)

add_library(stiction_common interval.cpp monotonic_clock.cpp)
target_include_directories(stiction_common PUBLIC ${PROJECT_SOURCE_DIR}/src
                                                  ${PROJECT_BINARY_DIR}/generated)
stiction_warnings(stiction_common)
add_library(stiction::common ALIAS stiction_common)
