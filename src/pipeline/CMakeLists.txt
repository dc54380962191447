jcsweep_add_library(pipeline
  SOURCES case_runner.cc estimate_recording.cc methods.cc table1.cc
          methods/paper.cc methods/one_sensor.cc methods/two_sensor.cc
  DEPS jcsweep_sim jcsweep_prep jcsweep_estimate jcsweep_score TBB::tbb)
