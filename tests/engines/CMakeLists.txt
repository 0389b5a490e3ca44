# The distributed engines against real daemons the tests start themselves:
# tools/slurm/submit.sh on a single-node Slurm (munged, slurmctld, slurmd in a
# temporary folder). The Dask test is python/tests/test_distributed.py
# (registered in python/: it needs the module).
add_test(NAME engines_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_submit_test.sh $<TARGET_FILE:lenswave>)
set_tests_properties(engines_slurm PROPERTIES TIMEOUT 180)
# The arrays submit.sh makes of a plan (tools/slurm/plan_stages.py), over random plans.
add_test(NAME engines_plan_stages
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/plan_stages_test.py)
