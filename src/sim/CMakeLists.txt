jcsweep_add_library(sim
  SOURCES ode.cc pendulum.cc sta.cc wobble.cc planar_mount.cc random.cc imu.cc paper_cases.cc sensor_errors.cc spherical.cc
          double_pendulum.cc arm.cc scenario.cc
  DEPS jcsweep_core SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
       SUNDIALS::sunlinsoldense)
