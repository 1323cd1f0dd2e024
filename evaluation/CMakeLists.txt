# ssf::evaluation — association, alignment and the metrics of DESIGN §6 (paper MAE,
# KITTI odometry, ATE, RPE), split per degradation label.
ssf_add_library(NAME evaluation
  SOURCES
    src/association.cpp
    src/alignment.cpp
    src/statistics.cpp
    src/absolute_error.cpp
    src/relative_error.cpp
    src/kitti_odometry.cpp
    src/motion_bias.cpp
    src/degradation_split.cpp
    src/evaluate.cpp
    src/evaluation_json.cpp
    src/relative_pose_csv.cpp
    src/mask_analysis.cpp
    src/frame_relative_error.cpp
    src/frame_baselines.cpp
  LINK_PUBLIC ssf::datasets nlohmann_json::nlohmann_json)
# The label structs (ssf/degradations/labels.h) are all the split needs; link the
# library when it is part of the build, else use its header alone.
if(TARGET ssf::degradations)
  target_link_libraries(ssf_evaluation PUBLIC ssf::degradations)
else()
  target_include_directories(ssf_evaluation PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/degradations/include>)
endif()
