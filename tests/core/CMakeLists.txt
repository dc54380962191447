jcsweep_add_test(errors_test.cc DEPS jcsweep_sweep jcsweep_io jcsweep_sim CLI11::CLI11)
