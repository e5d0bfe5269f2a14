# The `analog` backend: 4-20 mA through the Linux IIO sysfs ABI, with NAMUR NE43.
add_library(stiction_hal_analog
  analog_backend.cpp
  iio_paths.cpp
  ne43.cpp
  sysfs_channel.cpp)
target_include_directories(stiction_hal_analog PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stiction_hal_analog PUBLIC stiction::hal)
stiction_warnings(stiction_hal_analog)
add_library(stiction::hal_analog ALIAS stiction_hal_analog)
