jcsweep_add_library(sweep SOURCES spec.cc DEPS jcsweep_pipeline jcsweep_io tomlplusplus::tomlplusplus)
