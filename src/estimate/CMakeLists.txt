jcsweep_add_library(estimate
  SOURCES eq2.cc frame_solver.cc diagnostics.cc observability.cc two_sensor.cc
          banded_ldlt.cc batch_model.cc batch_gcv.cc batch_gauss_newton.cc batch_ceres.cc batch.cc
          gravity_batch.cc
          fit_covariance.cc sfo.cc windowed_som.cc vmm.cc som.cc post_filter.cc
  DEPS jcsweep_core jcsweep_prep Ceres::ceres TBB::tbb)
