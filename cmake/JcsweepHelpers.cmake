# jcsweep_add_library(NAME SOURCES ... DEPS ...)
#   One static library per pipeline stage: jcsweep_<NAME>, includes rooted at src/
#   (so code writes #include "sim/pendulum.h").
function(jcsweep_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(jcsweep_${name} STATIC ${ARG_SOURCES})
  target_include_directories(jcsweep_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(jcsweep_${name} PUBLIC ${ARG_DEPS})
endfunction()

# jcsweep_add_test(foo_test.cc DEPS ... [LABELS ...])
#   Turns one *_test.cc into a GoogleTest executable registered with ctest.
function(jcsweep_add_test source)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  # Tests that read shipped files (sweeps/, reports/) find them from here.
  target_compile_definitions(${name} PRIVATE JCSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label: "unit", or the one given. (gtest_discover_tests loses a list's escaping: the
  # generated set_tests_properties would read a second label as a property name, and
  # `ctest -L` would never see it.)
  set(label unit)
  if(ARG_LABELS)
    set(label ${ARG_LABELS})
  endif()
  # The statistics tests (many seeds) are the longest: ctest -j starts them first (COST), as a
  # fresh build has no timings of its own to schedule by.
  set(cost 0)
  if(label STREQUAL "statistics")
    set(cost 1000)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${label} COST ${cost}
    DISCOVERY_TIMEOUT 60)
endfunction()
