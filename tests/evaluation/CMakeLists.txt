# evaluation tests: known-answer checks of association, alignment and every metric,
# and the `ssf evaluate` command on small committed TUM fixtures (data/).
ssf_add_gtest(NAME evaluation_test
  SOURCES
    statistics_test.cpp
    association_test.cpp
    alignment_test.cpp
    kitti_odometry_test.cpp
    motion_bias_test.cpp
    relative_error_test.cpp
    evaluate_test.cpp
  LINK ssf::evaluation
  LABELS evaluation unit)

set(_eval_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Overlapping ranges (gt 100.0-104.9 s, estimate 102.05-106.95 s): 29 poses associate.
add_test(NAME evaluation_cli_overlap
  COMMAND $<TARGET_FILE:ssf> evaluate --gt ${_eval_data}/gt_100s.tum --est ${_eval_data}/est_102s.tum
          --format tum --align se3 --json ${CMAKE_CURRENT_BINARY_DIR}/cli_overlap.json)
set_tests_properties(evaluation_cli_overlap PROPERTIES LABELS "evaluation;cli"
  PASS_REGULAR_EXPRESSION "associated 29 of 50 estimate poses.*ATE")
# The same must exit with status 0 (PASS_REGULAR_EXPRESSION alone ignores the status).
add_test(NAME evaluation_cli_overlap_status
  COMMAND $<TARGET_FILE:ssf> evaluate --gt ${_eval_data}/gt_100s.tum --est ${_eval_data}/est_102s.tum --align posyaw)
set_tests_properties(evaluation_cli_overlap_status PROPERTIES LABELS "evaluation;cli")
# Disjoint ranges: non-zero exit ...
add_test(NAME evaluation_cli_no_overlap_fails
  COMMAND $<TARGET_FILE:ssf> evaluate --gt ${_eval_data}/gt_100s.tum --est ${_eval_data}/est_200s.tum --format tum)
set_tests_properties(evaluation_cli_no_overlap_fails PROPERTIES LABELS "evaluation;cli" WILL_FAIL TRUE)
# ... and a message naming both ranges and the unit assumed.
add_test(NAME evaluation_cli_no_overlap_message
  COMMAND $<TARGET_FILE:ssf> evaluate --gt ${_eval_data}/gt_100s.tum --est ${_eval_data}/est_200s.tum --format tum)
set_tests_properties(evaluation_cli_no_overlap_message PROPERTIES LABELS "evaluation;cli"
  PASS_REGULAR_EXPRESSION "gt_100s.tum' covers \\[100.000000, 104.900000\\] s \\(50 poses\\), stamps read as seconds \\(TUM\\).*est_200s.tum' covers \\[200.000000, 204.900000\\] s")

# KITTI devkit and paper-metric numbers against an independent Python re-implementation
# of the devkit on the real KITTI 07 ground truth (skipped when ../shared/data is absent).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME evaluation_kitti_devkit_crosscheck
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kitti_devkit_crosscheck.py $<TARGET_FILE:ssf>
            ${SSF_SHARED_DATA_DIR}/kitti_odometry_poses/07.txt ${CMAKE_CURRENT_BINARY_DIR}/kitti_crosscheck)
  set_tests_properties(evaluation_kitti_devkit_crosscheck PROPERTIES LABELS "evaluation;cli" SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "AGREE\n" FAIL_REGULAR_EXPRESSION "DISAGREE")
endif()

# Labels split every metric; the report folder gets its page, tables and figures.
add_test(NAME evaluation_cli_labels_and_report
  COMMAND $<TARGET_FILE:ssf> evaluate --gt ${_eval_data}/gt_100s.tum --est ${_eval_data}/est_102s.tum
          --labels ${_eval_data}/est_102s_labels.csv --kitti-lengths 1 2 --report ${CMAKE_CURRENT_BINARY_DIR}/cli_report)
set_tests_properties(evaluation_cli_labels_and_report PROPERTIES LABELS "evaluation;cli"
  PASS_REGULAR_EXPRESSION "per degradation.*blur_noise.*clean.*occlusion.*wrote report [^\n]*report.html")

# Fusion-mask selection rates (paper Fig. 4/5) on the hand-made pairs in data/masks/.
ssf_add_gtest(NAME evaluation_masks_test SOURCES mask_analysis_test.cpp LINK ssf::evaluation LABELS evaluation unit)
# `ssf masks` on the same files: the per-label table (hand-computed means) and the output files.
add_test(NAME evaluation_cli_masks
  COMMAND $<TARGET_FILE:ssf> masks --measurements ${_eval_data}/masks/measurements.csv --gt ${_eval_data}/masks/gt.csv
          --labels ${_eval_data}/masks/labels.csv --angular-bin-width 25 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_masks)
set_tests_properties(evaluation_cli_masks PROPERTIES LABELS "evaluation;cli"
  PASS_REGULAR_EXPRESSION "all +6   0.683   0.380\n  clean +3   0.567   0.467\n  occlusion +2   0.900   0.250\n  blur_noise +1   0.600     n/a\n  missing_imu +1   0.600     n/a\nwrote ")

# The paper's per-frame relative pose error at camera frame times (missing frames counted)
# and its baselines: constant velocity (hand-computed) and gyro integration (analytic rate).
ssf_add_gtest(NAME evaluation_frame_metrics_test
  SOURCES frame_relative_error_test.cpp frame_baselines_test.cpp
  LINK ssf::evaluation
  LABELS evaluation unit)
