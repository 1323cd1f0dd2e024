# ssf::pipeline: estimators by name, a sequence as runner input, ground-truth states.
ssf_add_gtest(NAME pipeline_estimator_registry_test
  SOURCES estimator_registry_test.cpp
  LINK ssf::pipeline ssf::simulator ssf::frontends
  LABELS pipeline unit)
if(SSF_WITH_TORCH)
  target_compile_definitions(pipeline_estimator_registry_test PRIVATE SSF_TEST_WITH_LEARNED)
endif()

ssf_add_gtest(NAME pipeline_ground_truth_state_test
  SOURCES ground_truth_state_test.cpp
  LINK ssf::pipeline
  LABELS pipeline unit)

# The real V1_01 excerpt at rest, static start, default options (zero-velocity updates).
ssf_add_gtest(NAME pipeline_still_start_real_data_test
  SOURCES still_start_real_data_test.cpp
  LINK ssf::pipeline ssf::datasets
  LABELS pipeline real_data)
