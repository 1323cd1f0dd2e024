# The held-out check of the hybrid's translation-bias state (learned.translation_bias_*, the
# default since it was chosen on replays of worlds 9001-9003 and 9011-9014) on the two sets of
# worlds no setting was tuned on: hybrid_fresh.yaml's (simulator seeds 61-63) and
# hybrid_heldout.yaml's (71-74).
#   ssf compare config/experiments/hybrid_bias.yaml --out out/hybrid_bias --jobs 2
name: hybrid-bias-heldout
description: Issue 9 check of the learned translation-bias state on worlds 61-63 and 71-74 - hybrid-soft/hard (default settings, translation-bias state) vs neural-soft/hard and MSCKF, normal / vision / all, degradation seeds 1-3.
initialization: ground-truth
seeds: [1, 2, 3]
single_kind_probability: 0.1
datasets:
  - {name: car61, kind: simulated, profile: car, seed: 61, duration_s: 20, resolution: 256x128}
  - {name: mav62, kind: simulated, profile: mav, seed: 62, duration_s: 20, resolution: 256x128}
  - {name: handheld63, kind: simulated, profile: handheld, seed: 63, duration_s: 30, resolution: 256x128}
  - {name: car71, kind: simulated, profile: car, seed: 71, duration_s: 20, resolution: 256x128}
  - {name: mav72, kind: simulated, profile: mav, seed: 72, duration_s: 20, resolution: 256x128}
  - {name: handheld73, kind: simulated, profile: handheld, seed: 73, duration_s: 30, resolution: 256x128}
  - {name: mav74, kind: simulated, profile: mav, seed: 74, duration_s: 20, resolution: 256x128}
conditions:
  - normal
  - vision
  - all
unregistered_estimators: fail
estimators:
  - neural-soft
  - neural-hard
  - hybrid-soft
  - hybrid-hard
  - msckf
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
