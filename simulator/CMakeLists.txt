# ssf::simulator — seeded textured worlds, a ray-cast renderer, smooth trajectories for
# the car / MAV / hand-held profiles, IMU synthesis and EuRoC ASL output.
ssf_add_library(NAME simulator
  SOURCES
    src/spline_trajectory.cpp
    src/imu_synthesizer.cpp
    src/texture.cpp
    src/world.cpp
    src/renderer.cpp
    src/material_library.cpp
    src/rounded_path.cpp
    src/street_builder.cpp
    src/car_scenario.cpp
    src/mav_scenario.cpp
    src/handheld_scenario.cpp
    src/scenario.cpp
    src/still_start.cpp
    src/simulation_config.cpp
    src/simulation.cpp
    src/flow_ground_truth.cpp
    src/spline_fit.cpp
    src/room_around_path.cpp
    src/street_along_route.cpp
    src/euroc_flight_simulation.cpp
    src/kitti_drive_simulation.cpp
  LINK_PUBLIC ssf::estimator ssf::datasets opencv_core
  LINK_PRIVATE yaml-cpp Ceres::ceres)
# Flow ground truth writes its validity masks as PNG.
target_link_libraries(ssf_simulator PRIVATE opencv_imgcodecs)
