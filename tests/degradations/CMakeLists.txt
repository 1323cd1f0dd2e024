# degradations tests: each effect measured on real output (see degradations/README.md).
ssf_add_gtest(NAME degradations_test
  SOURCES
    labels_test.cpp
    config_test.cpp
    image_degradations_test.cpp
    plan_test.cpp
    imu_degradations_test.cpp
    degraded_sequence_test.cpp
  LINK ssf::degradations opencv_imgproc opencv_imgcodecs
  LABELS degradations)

# `ssf degrade` then `ssf inspect` on the real EuRoC excerpt (skipped when absent).
add_test(NAME degradations_cli_degrade_inspect
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/degrade_cli_test.sh $<TARGET_FILE:ssf> ${SSF_SHARED_DATA_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_degrade_scratch)
set_tests_properties(degradations_cli_degrade_inspect PROPERTIES SKIP_RETURN_CODE 77 LABELS "degradations;cli")
