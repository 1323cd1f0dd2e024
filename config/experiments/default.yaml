# The default experiment of `ssf compare` (compiled into the binary; `ssf compare
# --print-default` prints it). Keys: config/experiments/README.md.
# Budget: <= 15 min on 2 cores with every estimator built (see the README's figures).
name: default
description: >-
  Simulated car (KITTI-like), MAV (EuRoC-like) and hand-held test sequences, clean and under the
  paper's degradations; classical, learned and hybrid estimators side by side.
initialization: ground-truth
seeds: [1]
# Each of the seven kinds alone (paper Table 1) happens at this rate.
single_kind_probability: 0.1
datasets:
  - {name: car, kind: simulated, profile: car, seed: 9001, duration_s: 20, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 9002, duration_s: 20, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 9003, duration_s: 30, resolution: 256x128}
  # Rendered along real motions (paper test splits: KITTI 07, EuRoC V2_02 held out), when
  # the shared data folder is beside the checkout (paths relative to the working directory
  # for this embedded default); skipped with a note otherwise.
  - {name: kitti07, kind: real_motion, profile: car, trajectory: ../shared/data/kitti_odometry_poses/07.txt,
     times: ../shared/data/kitti_odometry_poses/times_07.txt, max_frames: 200, resolution: 320x96, seed: 9004,
     optional: true}
  - {name: euroc_v202, kind: real_motion, profile: mav, trajectory: ../shared/data/euroc/V2_02_medium_imu_gt,
     max_frames: 300, resolution: 256x160, seed: 9005, optional: true}
conditions:
  - normal
  - vision
  - all
  - {name: occlusion, datasets: [car]}
  - {name: blur_noise, datasets: [car]}
  - {name: missing_image, datasets: [car]}
  - {name: imu_noise_bias, datasets: [car]}
  - {name: missing_imu, datasets: [car]}
  - {name: spatial_misalignment, datasets: [car]}
  - {name: temporal_misalignment, datasets: [car]}
# Robustness curves (report section "Robustness curves"): the vision preset and the
# all preset at rising event rates on the car and the MAV. Rate 0 and the preset's own
# rate (10 % / 5 %) share the runs of normal / vision / all, so each sweep adds two rates.
sweeps:
  - {name: vision_rate, preset: vision, rates: [0, 0.1, 0.25, 0.5], datasets: [car, mav]}
  - {name: all_rate, preset: all, rates: [0, 0.05, 0.15, 0.3], datasets: [car, mav]}
# Names this build does not register (e.g. learned ones without libtorch) are
# skipped with a note in the report.
unregistered_estimators: skip
estimators:
  - msckf
  - imu-dead-reckoning
  - optimizer-classical
  - msckf-learned
  - neural-vo
  - neural-direct
  - neural-soft
  - neural-hard
  - hybrid-direct
  - hybrid-soft
  - hybrid-hard
  - optimizer-full
metrics:
  alignment: posyaw
  # Short simulated paths: KITTI-style segments of tens of metres, not 100..800 m.
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
