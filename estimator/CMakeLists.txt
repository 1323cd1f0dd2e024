# ssf::estimator — the library users link: geometry, sensor models, calibration,
# and (later) propagation, MSCKF, the sliding-window problem and the runner.
ssf_add_library(NAME estimator
  SOURCES
    src/input_error.cpp
    src/so3.cpp
    src/se3.cpp
    src/camera.cpp
    src/imu_state.cpp
    src/imu_propagation.cpp
    src/static_initializer.cpp
    src/dead_reckoning.cpp
    src/runner.cpp
    src/triangulation.cpp
    src/msckf_chi_square.cpp
    src/msckf_state.cpp
    src/msckf_update.cpp
    src/msckf_health.cpp
    src/msckf_filter.cpp
    src/msckf_estimator.cpp
    src/relative_pose_measurement.cpp

  LINK_PUBLIC Eigen3::Eigen)

# ssf::optimizer — the sliding-window Ceres problem (IMU preintegration, learned and
# visual residuals, marginalization). A separate target so the filter and its tests
# never link Ceres.
ssf_add_library(NAME optimizer
  SOURCES
    src/optimizer/pose_manifold.cpp

  LINK_PUBLIC ssf::estimator Ceres::ceres)
