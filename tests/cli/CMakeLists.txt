# The command's contract: exit status 0 on success, 2 on bad input, messages on stderr.
set(CROPLINE_BIN $<TARGET_FILE:cropline>)
set(EXAMPLES ${PROJECT_SOURCE_DIR}/scenarios/examples)
set(MALFORMED ${PROJECT_SOURCE_DIR}/tests/scenarios/malformed)

add_test(NAME cli.validate_ok COMMAND ${CROPLINE_BIN} validate ${EXAMPLES}/mm1.toml)
set_tests_properties(cli.validate_ok PROPERTIES PASS_REGULAR_EXPRESSION "valid: scenario 'M/M/1, rho 0.9', 4 components, 3 transfers")

add_test(NAME cli.validate_bad_exits_2 COMMAND ${CMAKE_COMMAND} -DCMD=${CROPLINE_BIN} -DARGS=validate;${MALFORMED}/15_wrong_dimension_horizon.toml -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.missing_file_exits_2 COMMAND ${CMAKE_COMMAND} -DCMD=${CROPLINE_BIN} -DARGS=run;/nonexistent.toml -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.bad_option_exits_2 COMMAND ${CMAKE_COMMAND} -DCMD=${CROPLINE_BIN} -DARGS=run;${EXAMPLES}/mm1.toml;--replications;0 -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.bad_horizon_exits_2 COMMAND ${CMAKE_COMMAND} -DCMD=${CROPLINE_BIN} -DARGS=run;${EXAMPLES}/mm1.toml;--horizon;8 -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.run_json COMMAND ${CROPLINE_BIN} run ${EXAMPLES}/three_station_line.toml --json --replications 2 --horizon "2000 s")
set_tests_properties(cli.run_json PROPERTIES PASS_REGULAR_EXPRESSION "\"throughput_per_h\": {")
add_test(NAME cli.analyze COMMAND ${CROPLINE_BIN} analyze ${EXAMPLES}/three_station_line.toml)
set_tests_properties(cli.analyze PROPERTIES PASS_REGULAR_EXPRESSION "throughput_per_h 2611.28")
add_test(NAME cli.analyze_refuses_unsuitable_line COMMAND ${CMAKE_COMMAND} -DCMD=${CROPLINE_BIN} -DARGS=analyze;${EXAMPLES}/mm1.toml -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
