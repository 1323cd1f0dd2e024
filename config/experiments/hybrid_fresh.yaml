# hybrid_test.yaml with fresh worlds: the hybrid settings of issue 9 were chosen on replays of
# hybrid_test.yaml's worlds 9001-9003, so this is the held-out check of those settings.
#   ssf compare config/experiments/hybrid_fresh.yaml --out out/hybrid_fresh --jobs 2
name: hybrid-test-fresh
description: Issue 9 check on worlds no setting was tuned on (simulator seeds 61-63) - hybrid-soft/hard vs neural-soft/hard vs MSCKF, normal / vision / all, degradation seeds 1-3.
initialization: ground-truth
seeds: [1, 2, 3]
single_kind_probability: 0.1
datasets:
  - {name: car, kind: simulated, profile: car, seed: 61, duration_s: 20, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 62, duration_s: 20, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 63, duration_s: 30, resolution: 256x128}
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
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
