stiction_test(config_test
  SOURCES ini_file_test.cpp schema_test.cpp
  LIBS stiction::config
  LABELS unit config)
