find_package(Git QUIET)
set(JCSWEEP_VERSION_STRING "${PROJECT_VERSION}")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _describe_result)
  if(_describe_result EQUAL 0 AND _describe)
    set(JCSWEEP_VERSION_STRING "${PROJECT_VERSION}-g${_describe}")
  endif()
endif()
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.h @ONLY)

add_executable(jcsweep
  main.cc thread_limit.cc table1_command.cc simulate_command.cc estimate_command.cc)
target_include_directories(jcsweep PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(jcsweep PRIVATE jcsweep_report jcsweep_pipeline jcsweep_io
                      CLI11::CLI11 TBB::tbb ${OpenCV_LIBS})
