jcsweep_add_library(score SOURCES stats.cc score.cc intervals.cc confound.cc DEPS jcsweep_core Eigen3::Eigen)
