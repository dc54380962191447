jcsweep_add_test(spec_test.cc DEPS jcsweep_sweep)
