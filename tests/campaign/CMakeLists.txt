# tests/campaign: dct-campaign (sil/campaign) on a LocalCluster and on a real dask-scheduler
# with two dask-worker processes inside a private network namespace (label sil; Debian's
# python3-distributed, tools/packages/sil.txt).
if(TARGET dct-sil AND TARGET dct-plant-sim)
  add_test(NAME sil_campaign_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.py -v)
  set_tests_properties(sil_campaign_test PROPERTIES LABELS sil TIMEOUT 600
    ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR};TEST_TMPDIR=${DCT_TEST_TMPDIR}")
endif()

# The fault campaign (dct-fault-campaign): 21 fault kinds x 3 launch phases x 2 launch modes,
# each cell held to its stated reaction (detected with its code, safe within the stated time,
# no re-closing, no torque against the brake; the jerk of every safe-state entry measured); a
# control that must fail; the judges on synthetic traces (docs/campaign.md).
if(TARGET dct-sil)
  add_test(NAME sil_fault_campaign_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_campaign_test.py -v)
  set_tests_properties(sil_fault_campaign_test PROPERTIES LABELS sil TIMEOUT 600
    ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR};TEST_TMPDIR=${DCT_TEST_TMPDIR}")
endif()

# The summary's pass rate by parameter on synthetic rows (no SIL run: seconds).
add_test(NAME sil_campaign_outputs_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_outputs_test.py -v)
set_tests_properties(sil_campaign_outputs_test PROPERTIES LABELS sil TIMEOUT 60)
