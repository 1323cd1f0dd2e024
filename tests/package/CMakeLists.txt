# Installs this build into a scratch prefix, then configures, builds and runs a
# program outside the tree against it with find_package(ssf).
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSSF_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DSSF_CONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/examples/find_package_consumer
    -DSSF_RUN_ESTIMATOR_SOURCE=${PROJECT_SOURCE_DIR}/examples/run_estimator
    -DSSF_BY_NAME_SOURCE=${PROJECT_SOURCE_DIR}/examples/estimators_by_name
    -DSSF_WITH_TORCH=${SSF_WITH_TORCH}
    -DSSF_LEARNED_ODOMETRY_SOURCE=${PROJECT_SOURCE_DIR}/examples/learned_odometry
    -DSSF_SCRATCH=${PROJECT_BINARY_DIR}/test_tmp/package
    -DSSF_EUROC_EXCERPT=${SSF_SHARED_DATA_DIR}/euroc/V1_01_easy_excerpt
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES
  LABELS package TIMEOUT 600)
