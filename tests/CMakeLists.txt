add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(prep)
add_subdirectory(estimate)
add_subdirectory(score)
add_subdirectory(io)
add_subdirectory(plot)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(cli)
add_subdirectory(sweep)
add_subdirectory(slurm)
add_subdirectory(layering)

# src/ and tests/ formatted as .clang-format says (clang-format 14, Debian 12's).
add_test(NAME format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS format)
