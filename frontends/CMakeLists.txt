# ssf::frontends — measurement front ends. The KLT feature tracker lives here (OpenCV
# only); the learned relative-pose front end will join through its own small interface,
# so nothing in this target depends on libtorch.
ssf_add_library(NAME frontends
  SOURCES
    src/klt_options.cpp
    src/pyramidal_flow.cpp
    src/affine_refinement.cpp
    src/grid_detector.cpp
    src/epipolar_ransac.cpp
    src/klt_tracker.cpp
    src/tracker_factory.cpp
    src/tracker_config_yaml.cpp
    src/track_drawing.cpp
    src/klt_observation_source.cpp
  LINK_PUBLIC ssf::estimator opencv_core opencv_imgproc
  LINK_PRIVATE opencv_video opencv_calib3d opencv_features2d yaml-cpp)
