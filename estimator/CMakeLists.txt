# ssf::estimator — sensor models, calibration, IMU propagation, the initializers, the
# MSCKF and the runner, on the vocabulary of ssf::core.
ssf_add_library(NAME estimator
  SOURCES
    src/camera.cpp
    src/imu_state.cpp
    src/imu_propagation.cpp
    src/static_initializer.cpp
    src/dynamic_initializer.cpp
    src/initialization_mode.cpp
    src/dead_reckoning.cpp
    src/runner.cpp
    src/triangulation.cpp
    src/msckf_state.cpp
    src/msckf_update.cpp
    src/msckf_health.cpp
    src/msckf_consistency_monitor.cpp
    src/msckf_filter.cpp
    src/msckf_relative_pose_update.cpp
    src/msckf_estimator.cpp
    src/zero_velocity_detector.cpp
    src/zero_velocity_update.cpp
    src/relative_pose_measurement.cpp
    src/neural_odometry.cpp
    src/initialization_config.cpp
    src/msckf_config.cpp

  LINK_PUBLIC ssf::core
  LINK_PRIVATE yaml-cpp)

# ssf::optimizer — the sliding-window Ceres problem (IMU preintegration, learned and
# visual residuals, marginalization). A separate target so the filter and its tests
# never link Ceres.
ssf_add_library(NAME optimizer
  SOURCES
    src/optimizer/pose_manifold.cpp
    src/optimizer/imu_preintegration.cpp
    src/optimizer/imu_factor.cpp
    src/optimizer/marginalization.cpp
    src/optimizer/se3_jacobian.cpp
    src/optimizer/relative_pose_factor.cpp
    src/optimizer/gauss_markov_factor.cpp
    src/optimizer/reprojection_factor.cpp
    src/optimizer/sliding_window_options.cpp
    src/optimizer/robust_loss.cpp
    src/optimizer/learned_residual_weighting.cpp
    src/optimizer/sliding_window_estimator.cpp
    src/optimizer/sliding_window_start.cpp
    src/optimizer/sliding_window_state.cpp
    src/optimizer/sliding_window_prediction.cpp
    src/optimizer/sliding_window_learned_gate.cpp
    src/optimizer/sliding_window_problem.cpp
    src/optimizer/sliding_window_tracks.cpp
    src/optimizer/sliding_window_zero_velocity.cpp
    src/optimizer/sliding_window_gating.cpp
    src/optimizer/sliding_window_health.cpp
    src/optimizer/sliding_window_marginalization.cpp
    src/optimizer/sliding_window_diagnostics.cpp
    src/optimizer/sliding_window_config.cpp
    src/optimizer/replayed_relative_pose_source.cpp
    src/optimizer/learned_rotation_consistency.cpp
    src/optimizer/learned_translation_whiteness.cpp

  LINK_PUBLIC ssf::estimator Ceres::ceres
  LINK_PRIVATE yaml-cpp)
