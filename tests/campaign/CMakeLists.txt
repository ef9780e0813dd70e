# Campaigns (deploy/campaign.sh, deploy/campaign/): the campaign file's validation, local and
# distributed campaigns, bit-equality across concurrency and engines, resume after SIGKILL,
# a real one-node Slurm cluster. Domains 216-223 (a test at concurrency 2 uses its domain and the next). Label campaign only: the points are the
# services of the integration tests, already run under ASan there.
function(gyrocosim_campaign_test name domain timeout)
  add_test(NAME campaign.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(campaign.${name} PROPERTIES LABELS campaign TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
endfunction()

gyrocosim_campaign_test(validation 216 120)   # no DDS, as local
gyrocosim_campaign_test(local 217 120)
gyrocosim_campaign_test(distributed 218 180)
gyrocosim_campaign_test(resume 220 300)
gyrocosim_campaign_test(slurm 222 180)
