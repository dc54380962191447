jcsweep_add_test(plot_test.cc DEPS jcsweep_report)
