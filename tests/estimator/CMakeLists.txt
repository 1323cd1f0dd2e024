# estimator tests: geometry (SO3/SE3), camera models, IMU noise model.
ssf_add_gtest(NAME estimator_lie_group_test
  SOURCES so3_test.cpp se3_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

# OpenCV serves as an independent reference implementation of the camera models.
ssf_add_gtest(NAME estimator_camera_test
  SOURCES camera_test.cpp
  LINK ssf::estimator opencv_core opencv_calib3d
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_imu_test
  SOURCES imu_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_imu_propagation_test
  SOURCES imu_propagation_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_runner_test
  SOURCES runner_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_static_init_real_data_test
  SOURCES static_init_real_data_test.cpp
  LINK ssf::estimator ssf::datasets
  LABELS estimator real_data)

# MSCKF: triangulation, measurement Jacobians/nullspace/compression, and the
# feature-level simulation (drift, NEES, outliers, missing frames, IMU gaps, divergence).
ssf_add_gtest(NAME estimator_triangulation_test
  SOURCES triangulation_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_msckf_state_test
  SOURCES msckf_state_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_msckf_update_test
  SOURCES msckf_update_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

ssf_add_gtest(NAME estimator_msckf_simulation_test
  SOURCES msckf_simulation_test.cpp
  LINK ssf::estimator
  LABELS estimator integration)
