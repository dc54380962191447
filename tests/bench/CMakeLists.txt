# jcsweep_bench: one Google Benchmark per pipeline stage on Table 1's case 4
# (see stages_bench.cc). Not a ctest test: timings are not pass/fail on a
# shared machine. tests/bench/end_to_end.sh measures the CLI-level targets.
add_executable(jcsweep_bench stages_bench.cc)
target_link_libraries(jcsweep_bench PRIVATE
  jcsweep_sweep jcsweep_report jcsweep_pipeline benchmark::benchmark TBB::tbb)
