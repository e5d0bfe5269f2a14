# Host unit tests of the socketcan backend's pure parts (no CAN interface needed).
stiction_test(socketcan_codec_test
  SOURCES can_signal_test.cpp frame_map_test.cpp can_error_test.cpp
  LIBS stiction::hal_socketcan
  LABELS unit hal)
stiction_test(socketcan_config_test
  SOURCES socketcan_config_test.cpp
  LIBS stiction::daemon
  LABELS unit hal)
target_compile_definitions(socketcan_config_test PRIVATE
  STICTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
