# A real single-node Slurm (munged, slurmctld, slurmd on 127.0.0.1, all files
# under work/): smoke.toml as a 4-task array + merge == an unsharded run.
# Needs root and third_party_notes/install-slurm-test.sh.
add_test(NAME slurm_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:jcsweep>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(slurm_array PROPERTIES LABELS "slurm" TIMEOUT 600 RUN_SERIAL TRUE)
