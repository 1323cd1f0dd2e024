# hybrid_test.yaml on a second set of fresh worlds (simulator seeds 71-74). hybrid_fresh.yaml (61-63)
# found the MAV cells losing; the fix (learned.translation_correlation_frames, imu_gate_confidence)
# was chosen on worlds 9001-9003 and 9011-9014, so this is its held-out check.
#   ssf compare config/experiments/hybrid_heldout.yaml --out out/hybrid_heldout --jobs 2
name: hybrid-test-heldout
description: Issue 9 check on a second set of worlds no setting was tuned on (simulator seeds 71-74) - hybrid-soft/hard vs neural-soft/hard vs MSCKF, normal / vision / all, degradation seeds 1-3.
initialization: ground-truth
seeds: [1, 2, 3]
single_kind_probability: 0.1
datasets:
  - {name: car, kind: simulated, profile: car, seed: 71, duration_s: 20, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 72, duration_s: 20, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 73, duration_s: 30, resolution: 256x128}
  - {name: mav2, kind: simulated, profile: mav, seed: 74, duration_s: 20, resolution: 256x128}
conditions:
  - normal
  - vision
  - all
unregistered_estimators: fail
estimators:
  - msckf
  - neural-soft
  - neural-hard
  - hybrid-soft
  - hybrid-hard
  # the same with the learned translation weighted for its correlated errors (not the default)
  - {name: hybrid-soft, label: hybrid-soft-correlated, estimator_config: ../estimators/sliding_window_correlated.yaml}
  - {name: hybrid-hard, label: hybrid-hard-correlated, estimator_config: ../estimators/sliding_window_correlated.yaml}
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
