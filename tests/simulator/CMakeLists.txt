# simulator tests (small resolutions and short sequences: the whole folder runs in well under a minute)
ssf_add_gtest(NAME simulator_spline_test SOURCES spline_trajectory_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_imu_test SOURCES imu_synthesizer_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_render_test SOURCES world_renderer_test.cpp LINK ssf::simulator opencv_imgproc
              LABELS simulator)
ssf_add_gtest(NAME simulator_sequence_test SOURCES simulation_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_config_test SOURCES simulation_config_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_klt_test SOURCES klt_test.cpp LINK ssf::simulator opencv_imgproc opencv_video
              LABELS simulator)
# The still start in front of a profile's motion (still_start_s).
ssf_add_gtest(NAME simulator_still_start_test SOURCES still_start_test.cpp LINK ssf::simulator LABELS simulator)
# real motions: rendering along real EuRoC flights and KITTI drives (skip without ../shared/data)
ssf_add_gtest(NAME simulator_euroc_flight_test SOURCES euroc_flight_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_kitti_drive_test SOURCES kitti_drive_test.cpp LINK ssf::simulator LABELS simulator)
# Threaded rendering (RenderOptions::threads) gives byte-identical images for any thread count.
ssf_add_gtest(NAME simulator_parallel_render_test SOURCES parallel_render_test.cpp LINK ssf::simulator LABELS simulator)
# Exact optical flow from the renderer's depth (analytic translation / rotation / occlusion cases, .flo files).
ssf_add_gtest(NAME simulator_flow_test SOURCES flow_ground_truth_test.cpp LINK ssf::simulator opencv_imgcodecs opencv_imgproc
              LABELS simulator)
add_test(NAME simulator_real_motion_cli
  COMMAND ${CMAKE_COMMAND} -DSSF=$<TARGET_FILE:ssf> -DDATA=${SSF_SHARED_DATA_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/real_motion_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/real_motion_cli_test.cmake)
set_tests_properties(simulator_real_motion_cli PROPERTIES SKIP_REGULAR_EXPRESSION "real data not found" LABELS "simulator;cli")
