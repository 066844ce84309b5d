# scripts/validate-paper --smoke (issues #8, #20): the whole validation campaign in miniature (200
# particles, 0.3 s, two points per sweep), then the checks of check_smoke.py on the document it
# writes into a temporary directory. About 2 minutes in release on two cores.
add_test(NAME validate_paper_smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_smoke.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:chuteflow>)
set_tests_properties(validate_paper_smoke PROPERTIES LABELS "validation" TIMEOUT 600 RUN_SERIAL TRUE)
# The rule that freezes the rolling friction mu_r (issue #20), on hand-made sweeps (1-2 s: importing matplotlib is most
# of it; the timeout is generous because on two loaded cores that import alone took a minute).
add_test(NAME validate_calibration_choice
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.py ${PROJECT_SOURCE_DIR})
set_tests_properties(validate_calibration_choice PROPERTIES LABELS "validation" TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts")
