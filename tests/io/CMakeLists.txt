jcsweep_add_test(recording_csv_test.cc DEPS jcsweep_io)
jcsweep_add_test(atomic_file_test.cc DEPS jcsweep_io)
jcsweep_add_test(csv_test.cc DEPS jcsweep_io)
