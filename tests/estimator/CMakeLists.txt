# estimator tests: camera models, IMU noise model.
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

# Slow-drift detection: windowed NIS / rejection tests and the filter on a wrong extrinsic.
ssf_add_gtest(NAME estimator_msckf_consistency_monitor_test
  SOURCES msckf_consistency_monitor_test.cpp
  LINK ssf::estimator
  LABELS estimator integration)

# Sliding-window estimator (estimator/optimizer/): its factors' analytic Jacobians
# against numeric differences through the pose manifold.
ssf_add_gtest(NAME estimator_sliding_window_factors_test
  SOURCES sliding_window_factors_test.cpp
  LINK ssf::optimizer
  LABELS estimator unit)

# msckf-learned: the relative-pose EKF update (Jacobians, invariance, gating) and a
# ground-truth-replaying relative-pose source on the feature-level simulation.
ssf_add_gtest(NAME estimator_msckf_relative_pose_test
  SOURCES msckf_relative_pose_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

# Neural-only odometry integrates relative poses from a (torch-free) replaying source.
ssf_add_gtest(NAME estimator_neural_odometry_test
  SOURCES neural_odometry_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

# MSCKF static initialization with the visual stillness check (feature disparity).
ssf_add_gtest(NAME estimator_msckf_static_init_test
  SOURCES msckf_static_init_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

# IMU preintegration, IMU factor and marginalization (estimator/optimizer/): closed
# forms, bias Jacobians and the covariance against Monte-Carlo, the factor's analytic
# Jacobians against numeric ones through the manifold, and the marginalization prior
# against full-window solutions (linear toy, nonlinear IMU chain).
ssf_add_gtest(NAME estimator_optimizer_factors_test
  SOURCES imu_preintegration_test.cpp imu_factor_test.cpp marginalization_test.cpp
  LINK ssf::optimizer
  LABELS estimator unit)

# Preintegrated deltas against ground-truth deltas on the real EuRoC V1_02 flight.
ssf_add_gtest(NAME estimator_imu_preintegration_real_data_test
  SOURCES imu_preintegration_real_data_test.cpp
  LINK ssf::optimizer ssf::datasets
  LABELS estimator real_data)

# The sliding-window estimator on the feature-level simulation (classical, hybrid with a
# replayed noisy relative-pose source) and its YAML; then missing frames / IMU holes and
# an injected divergence.
ssf_add_gtest(NAME estimator_sliding_window_estimator_test
  SOURCES sliding_window_estimator_test.cpp
  LINK ssf::optimizer
  LABELS estimator integration)

ssf_add_gtest(NAME estimator_sliding_window_robustness_test
  SOURCES sliding_window_robustness_test.cpp
  LINK ssf::optimizer
  LABELS estimator integration)

ssf_add_gtest(NAME estimator_sliding_window_health_test
  SOURCES sliding_window_health_test.cpp
  LINK ssf::optimizer
  LABELS estimator integration)

# The hybrid against a bad network: recorded measurements replayed reproduce the run;
# a drifting, overconfident network with outliers and IMU holes stays near the truth
# only with the gyro consistency check of the learned rotations.
ssf_add_gtest(NAME estimator_sliding_window_learned_robustness_test
  SOURCES sliding_window_learned_robustness_test.cpp
  LINK ssf::optimizer ssf::evaluation
  LABELS estimator integration)

# Bridged IMU holes (hole-length covariance of the unknown motion, biases kept) and the
# gyro floor of learned rotations: hand-derived covariance, preintegration bookkeeping, and
# the hybrid with a hole every second / a drifting learned rotation against ground truth.
ssf_add_gtest(NAME estimator_sliding_window_imu_hole_test
  SOURCES sliding_window_imu_hole_test.cpp
  LINK ssf::optimizer
  LABELS estimator integration)

# Zero-velocity updates: the stillness votes, a still platform held at rest, and a
# moving run on which the detector never fires.
ssf_add_gtest(NAME estimator_msckf_zero_velocity_test
  SOURCES msckf_zero_velocity_test.cpp
  LINK ssf::estimator
  LABELS estimator integration)

# The sliding window's zero-velocity factors: a still platform held at rest, the gyro bias
# at rest, a still camera that is no divergence, and a moving run it never fires on.
ssf_add_gtest(NAME estimator_sliding_window_zero_velocity_test
  SOURCES sliding_window_zero_velocity_test.cpp
  LINK ssf::optimizer
  LABELS estimator integration)

# The MSCKF's YAML section (estimator/include/ssf/estimator/msckf_config.h).
ssf_add_gtest(NAME estimator_msckf_config_test
  SOURCES msckf_config_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)

# Dynamic initialization on the feature-level simulation (dynamic_initializer.h).
ssf_add_gtest(NAME estimator_dynamic_initializer_test
  SOURCES dynamic_initializer_test.cpp
  LINK ssf::estimator
  LABELS estimator unit)
