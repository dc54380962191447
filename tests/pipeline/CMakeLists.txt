jcsweep_add_test(case_runner_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(methods_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(mechanisms_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(registry_test.cc DEPS jcsweep_pipeline jcsweep_sweep)
