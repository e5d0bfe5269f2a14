# The sysfs plant: sim::Plant behind a fake IIO tree (stiction-iio-plant and the
# library the tests use in-process).
find_package(CLI11 REQUIRED)

add_library(stiction_iio_plant fake_iio_tree.cpp iio_plant.cpp)
target_include_directories(stiction_iio_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stiction_iio_plant PUBLIC stiction::plant stiction::hal_analog)
stiction_warnings(stiction_iio_plant)
add_library(stiction::iio_plant ALIAS stiction_iio_plant)

add_executable(stiction-iio-plant stiction_iio_plant_main.cpp)
target_link_libraries(stiction-iio-plant PRIVATE stiction::iio_plant stiction::config CLI11::CLI11)
stiction_warnings(stiction-iio-plant)
