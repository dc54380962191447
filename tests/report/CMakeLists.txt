jcsweep_add_test(plot_test.cc DEPS jcsweep_report)
jcsweep_add_test(sweep_plots_test.cc DEPS jcsweep_report)
jcsweep_add_test(score_columns_test.cc DEPS jcsweep_report)
jcsweep_add_test(table1_report_test.cc DEPS jcsweep_report)
