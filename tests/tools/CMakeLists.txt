# CLI tests

# `ssf inspect` run as a process (the binary's path is compiled in).
ssf_add_gtest(NAME tools_cli_inspect_test
  SOURCES cli_inspect_test.cpp
  LINK nlohmann_json::nlohmann_json
  LABELS tools cli)
target_compile_definitions(tools_cli_inspect_test PRIVATE SSF_CLI_PATH="$<TARGET_FILE:ssf>")
add_dependencies(tools_cli_inspect_test ssf)

# `ssf run` end to end (run_cli_test.cmake): simulate once (fixture), then run cases on it.
set(SSF_RUN_TEST_DIR "${CMAKE_CURRENT_BINARY_DIR}/run_cli")
add_test(NAME tools_run_simulate_mav
  COMMAND ${CMAKE_COMMAND} -DSSF=$<TARGET_FILE:ssf> -DWORK=${SSF_RUN_TEST_DIR} -DCASE=simulate
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.cmake)
set_tests_properties(tools_run_simulate_mav PROPERTIES FIXTURES_SETUP ssf_run_mav LABELS "tools;cli")
foreach(run_case msckf_gt degraded)
  add_test(NAME tools_run_${run_case}
    COMMAND ${CMAKE_COMMAND} -DSSF=$<TARGET_FILE:ssf> -DWORK=${SSF_RUN_TEST_DIR} -DCASE=${run_case}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.cmake)
  set_tests_properties(tools_run_${run_case} PROPERTIES FIXTURES_REQUIRED ssf_run_mav LABELS "tools;cli")
endforeach()
add_test(NAME tools_run_bad_path
  COMMAND ${CMAKE_COMMAND} -DSSF=$<TARGET_FILE:ssf> -DWORK=${SSF_RUN_TEST_DIR}_bad -DCASE=bad_path
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.cmake)
set_tests_properties(tools_run_bad_path PROPERTIES LABELS "tools;cli")

# The KLT -> MSCKF observation glue `ssf run` uses (frontends/klt_observation_source.h).
ssf_add_gtest(NAME tools_run_observation_source_test
  SOURCES run_observation_source_test.cpp
  LINK ssf::frontends opencv_imgproc
  LABELS tools frontends)
