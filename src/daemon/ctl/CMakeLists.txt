# The operator interface: the control socket (server for stictiond, client for
# stictionctl), request validation, status rendering, and stictionctl itself.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_library(stiction_ctl
  control_client.cpp
  control_server.cpp
  protocol.cpp
  status_format.cpp)
target_include_directories(stiction_ctl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stiction_ctl
  PUBLIC stiction::control nlohmann_json::nlohmann_json Threads::Threads)
stiction_warnings(stiction_ctl)
add_library(stiction::ctl ALIAS stiction_ctl)

add_executable(stictionctl stictionctl_main.cpp)
target_link_libraries(stictionctl PRIVATE stiction::ctl CLI11::CLI11)
target_compile_definitions(stictionctl PRIVATE STICTION_VERSION="${PROJECT_VERSION}")
stiction_warnings(stictionctl)
