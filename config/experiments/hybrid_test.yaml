name: hybrid-test
description: Issue 9 check - hybrid-soft/hard vs neural-soft/hard vs MSCKF on held-out simulated test worlds (seeds 9001-9003), normal / vision / all, degradation seeds 1-3.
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
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
