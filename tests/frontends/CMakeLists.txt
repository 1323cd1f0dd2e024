# frontends tests: the KLT tracker and its steps on synthetic images (exact shifts,
# injected outliers) and on the real EuRoC excerpt (skipped when the data is absent).
ssf_add_gtest(NAME frontends_klt_test
  SOURCES
    klt_options_test.cpp
    pyramidal_flow_test.cpp
    grid_detector_test.cpp
    epipolar_ransac_test.cpp
    klt_tracker_synthetic_test.cpp
    klt_anchor_refinement_test.cpp
    klt_tracker_euroc_test.cpp
    track_drawing_test.cpp
    tracker_config_test.cpp
  LINK ssf::frontends ssf::datasets opencv_core opencv_imgproc opencv_calib3d
  LABELS frontends unit)
