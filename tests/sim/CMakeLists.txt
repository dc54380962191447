jcsweep_add_test(pendulum_test.cc DEPS jcsweep_sim)
jcsweep_add_test(imu_test.cc DEPS jcsweep_sim)
