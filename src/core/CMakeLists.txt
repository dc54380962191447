add_library(jcsweep_core INTERFACE)
target_include_directories(jcsweep_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jcsweep_core INTERFACE Eigen3::Eigen)
