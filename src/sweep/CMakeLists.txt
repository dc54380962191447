jcsweep_add_library(sweep
  SOURCES parameters.cc spec.cc table1_cases.cc results.cc runner.cc gate.cc
  DEPS jcsweep_pipeline jcsweep_io jcsweep_report jcsweep_toml TBB::tbb)
