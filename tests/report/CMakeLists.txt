jcsweep_add_test(sweep_plots_test.cc DEPS jcsweep_report)
