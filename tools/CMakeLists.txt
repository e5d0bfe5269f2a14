if(STICTION_BENCHMARKS)
  add_subdirectory(bench)
endif()
