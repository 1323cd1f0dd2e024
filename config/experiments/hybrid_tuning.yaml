# The hybrid's tuning worlds (simulator seeds 9001-9003, those of hybrid_test.yaml, on which
# its settings may be chosen) with the default and the correlated weighting of the learned
# translation side by side: the check behind a change of the sliding window's defaults.
# Its held-out counterparts are hybrid_fresh.yaml, hybrid_heldout.yaml and hybrid_bias.yaml.
#   ssf compare config/experiments/hybrid_tuning.yaml --out out/hybrid_tuning --jobs 2
name: hybrid-tuning
description: The tuning worlds 9001-9003 - hybrid-soft/hard with the default and the correlated weighting, beside neural-soft/hard and the MSCKF; normal / vision / all, degradation seeds 1-3.
initialization: ground-truth
seeds: [1, 2, 3]
single_kind_probability: 0.1
datasets:
  - {name: car, kind: simulated, profile: car, seed: 9001, duration_s: 20, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 9002, duration_s: 20, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 9003, duration_s: 30, resolution: 256x128}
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
  - {name: hybrid-soft, label: hybrid-soft-correlated, estimator_config: ../estimators/sliding_window_correlated.yaml}
  - {name: hybrid-hard, label: hybrid-hard-correlated, estimator_config: ../estimators/sliding_window_correlated.yaml}
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
