# simulator tests (small resolutions and short sequences: the whole folder runs in well under a minute)
ssf_add_gtest(NAME simulator_spline_test SOURCES spline_trajectory_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_imu_test SOURCES imu_synthesizer_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_render_test SOURCES world_renderer_test.cpp LINK ssf::simulator opencv_imgproc
              LABELS simulator)
ssf_add_gtest(NAME simulator_sequence_test SOURCES simulation_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_config_test SOURCES simulation_config_test.cpp LINK ssf::simulator LABELS simulator)
ssf_add_gtest(NAME simulator_klt_test SOURCES klt_test.cpp LINK ssf::simulator opencv_imgproc opencv_video
              LABELS simulator)
