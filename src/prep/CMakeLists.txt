jcsweep_add_library(prep SOURCES butterworth.cc spline.cc prepare.cc resample.cc noise_level.cc DEPS jcsweep_core Eigen3::Eigen)
