jcsweep_add_test(spec_test.cc DEPS jcsweep_sweep)
jcsweep_add_test(parameters_test.cc DEPS jcsweep_sweep)
jcsweep_add_test(results_test.cc DEPS jcsweep_sweep)
jcsweep_add_test(runner_test.cc DEPS jcsweep_sweep)
# gate_test reads the committed reports/moving_sta/summary.csv.gz through zlib.
find_package(ZLIB REQUIRED)
jcsweep_add_test(gate_test.cc DEPS jcsweep_sweep ZLIB::ZLIB)
jcsweep_add_test(table1_cases_test.cc DEPS jcsweep_sweep)

# kill -9 at several moments, then --resume: equal to an uninterrupted run.
add_test(NAME sweep_kill_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume_test.sh $<TARGET_FILE:jcsweep>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/resume.toml ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)
set_tests_properties(sweep_kill_resume PROPERTIES LABELS "cli;sweep" TIMEOUT 300)

# The shipped sweeps: smoke runs; table1.toml == `jcsweep table1` and passes
# sweeps/gates/table1.toml.
add_test(NAME sweep_shipped
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shipped_sweeps_test.sh $<TARGET_FILE:jcsweep>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/shipped)
set_tests_properties(sweep_shipped PROPERTIES LABELS "cli;sweep;accuracy" TIMEOUT 300)

# --shard K/N by hand (N = 1, 3, 7) and merge: equal to an unsharded run.
add_test(NAME sweep_shards
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shard_test.sh $<TARGET_FILE:jcsweep>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/resume.toml ${CMAKE_CURRENT_BINARY_DIR}/shards)
set_tests_properties(sweep_shards PROPERTIES LABELS "cli;sweep" TIMEOUT 300)
