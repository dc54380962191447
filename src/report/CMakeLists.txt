jcsweep_add_library(report
  SOURCES paper_table1.cc estimate_report.cc score_columns.cc table1_report.cc sweep_plots.cc
  DEPS jcsweep_core jcsweep_pipeline jcsweep_io jcsweep_score jcsweep_plot ${OpenCV_LIBS})
