jcsweep_add_test(stats_test.cc DEPS jcsweep_score)
jcsweep_add_test(score_test.cc DEPS jcsweep_score)
jcsweep_add_test(confound_test.cc DEPS jcsweep_score jcsweep_estimate)
jcsweep_add_test(intervals_test.cc DEPS jcsweep_score)
