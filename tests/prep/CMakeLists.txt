jcsweep_add_test(butterworth_test.cc DEPS jcsweep_prep)
jcsweep_add_test(spline_test.cc DEPS jcsweep_prep)
jcsweep_add_test(resample_test.cc DEPS jcsweep_prep)
jcsweep_add_test(prepare_test.cc DEPS jcsweep_prep)
