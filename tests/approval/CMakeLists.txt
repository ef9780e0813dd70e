# Motion (issue 15): manoeuvres and recorded tracks through the services, and the approval
# suite's short form (deploy/approval.sh --short). Label motion; domains 161-169.
add_test(NAME motion.distributed_motion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed_motion.sh ${CMAKE_BINARY_DIR}/bin 161
                 ${CMAKE_CURRENT_BINARY_DIR}/distributed_motion)
set_tests_properties(motion.distributed_motion PROPERTIES LABELS motion TIMEOUT 180)
add_test(NAME motion.approval_short
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/approval_short.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_BINARY_DIR}/approval_short)
set_tests_properties(motion.approval_short PROPERTIES LABELS motion TIMEOUT 180)
