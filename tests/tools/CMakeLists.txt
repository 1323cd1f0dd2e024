# CLI tests

# `ssf inspect` run as a process (the binary's path is compiled in).
ssf_add_gtest(NAME tools_cli_inspect_test
  SOURCES cli_inspect_test.cpp
  LINK nlohmann_json::nlohmann_json
  LABELS tools cli)
target_compile_definitions(tools_cli_inspect_test PRIVATE SSF_CLI_PATH="$<TARGET_FILE:ssf>")
add_dependencies(tools_cli_inspect_test ssf)

# Bad input, faults and limits (issue 22): one table of broken datasets and command lines.
ssf_add_gtest(NAME tools_cli_bad_input_test
  SOURCES cli_bad_input_test.cpp
  LINK nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs
  LABELS tools cli)
target_compile_definitions(tools_cli_bad_input_test PRIVATE SSF_CLI_PATH="$<TARGET_FILE:ssf>")
target_include_directories(tools_cli_bad_input_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/ssf)
add_dependencies(tools_cli_bad_input_test ssf)

# `--print-config` of run, simulate, degrade and train, read back by the library.
ssf_add_gtest(NAME tools_cli_print_config_test
  SOURCES cli_print_config_test.cpp
  LINK ssf::simulator ssf::degradations ssf::optimizer ssf::frontends
  LABELS tools cli)
target_compile_definitions(tools_cli_print_config_test PRIVATE SSF_CLI_PATH="$<TARGET_FILE:ssf>"
                           $<$<BOOL:${SSF_WITH_TORCH}>:SSF_CLI_HAS_TORCH>)
add_dependencies(tools_cli_print_config_test ssf)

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

# `ssf compare` (compare_cli_test.cmake) on config/experiments/quick.yaml: the first run
# is the fixture; the rerun (cache, determinism) and the headless-Chromium screenshot use it.
set(SSF_COMPARE_TEST_DIR "${CMAKE_CURRENT_BINARY_DIR}/compare_cli")
find_program(SSF_CHROMIUM NAMES chromium chromium-browser google-chrome)
foreach(compare_case quick rerun shard bad_yaml screenshot)
  add_test(NAME tools_compare_${compare_case}
    COMMAND ${CMAKE_COMMAND} -DSSF=$<TARGET_FILE:ssf> -DWORK=${SSF_COMPARE_TEST_DIR}
            -DEXPERIMENT=${PROJECT_SOURCE_DIR}/config/experiments/quick.yaml -DCASE=${compare_case}
            -DCHROMIUM=${SSF_CHROMIUM} -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_cli_test.cmake)
  set_tests_properties(tools_compare_${compare_case} PROPERTIES LABELS "tools;cli;compare" TIMEOUT 600)
endforeach()
set_tests_properties(tools_compare_quick PROPERTIES FIXTURES_SETUP ssf_compare_quick)
set_tests_properties(tools_compare_rerun tools_compare_shard tools_compare_screenshot PROPERTIES FIXTURES_REQUIRED ssf_compare_quick)
# The screenshot reads what the rerun rewrites (atomically); keep them apart anyway.
set_tests_properties(tools_compare_screenshot PROPERTIES DEPENDS tools_compare_rerun)
