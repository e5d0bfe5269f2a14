stiction_test(common_test
  SOURCES fixed_ring_test.cpp integer_width_test.cpp interval_test.cpp param_issue_test.cpp
  LIBS stiction::common
  LABELS unit common)
