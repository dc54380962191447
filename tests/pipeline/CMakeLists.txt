jcsweep_add_test(case_runner_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(methods_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(mechanisms_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(registry_test.cc DEPS jcsweep_pipeline jcsweep_sweep)
jcsweep_add_test(estimate_recording_test.cc DEPS jcsweep_pipeline)
jcsweep_add_test(run_cases_test.cc DEPS jcsweep_pipeline)
# Many seeds of the same code paths: the release suite runs it, the sanitizer suites leave it
# out (label statistics; .ci/run).
jcsweep_add_test(stated_uncertainty_test.cc DEPS jcsweep_pipeline LABELS statistics)
