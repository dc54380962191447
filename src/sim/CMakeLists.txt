jcsweep_add_library(sim
  SOURCES pendulum.cc sta.cc random.cc imu.cc paper_cases.cc
  DEPS jcsweep_core SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
       SUNDIALS::sunlinsoldense)
