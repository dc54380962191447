# The layering of src/ against README.md's Allowed includes, and a test file for every unit.
jcsweep_add_test(include_layering_test.cc LABELS layering)
