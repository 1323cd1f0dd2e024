# learned/ tests (only with SSF_WITH_TORCH): one binary, so torch's start-up is paid once.
ssf_add_gtest(NAME learned_test
  SOURCES learned_config_test.cpp learned_network_test.cpp learned_mirror_test.cpp learned_device_test.cpp
          learned_frame_test.cpp
  LINK ssf::learned ssf::datasets ssf::degradations ssf::simulator ${TORCH_LIBRARIES} opencv_core
  LABELS learned)
target_include_directories(learned_test PRIVATE ${PROJECT_SOURCE_DIR}/learned/src)
# Flow pretraining of the visual encoder (issue 8 item 3).
ssf_add_gtest(NAME learned_flow_test
  SOURCES learned_flow_test.cpp
  LINK ssf::learned ssf::datasets ssf::simulator ${TORCH_LIBRARIES} opencv_core
  LABELS learned)
target_include_directories(learned_flow_test PRIVATE ${PROJECT_SOURCE_DIR}/learned/src)
