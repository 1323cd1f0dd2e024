# Held-out test of the learned front end (the paper's Tables 2-4 per-frame metric, with
# baselines): the four network variants beside IMU dead reckoning and the MSCKF, on data
# no training or validation sequence shares a world with. Keys: README.md here.
#   ssf compare config/experiments/learned_test.yaml --out out/learned_test --jobs 2
# Worlds: training uses simulator seeds 1001-1060 / 2001-2060 / 3001-3040 (car / hand-held /
# MAV), validation 111-112 / 211-212 / 311-312, and the real-motion renders seeds 500-509
# (KITTI) / 601-611 (EuRoC) (learned/render_training_data.sh; the weights shipped before
# 2026-12-19 used 101-102 / 201-202 / 301-303); the default experiment uses 9001-9005,
# quick 7001-7002.
# Seeds 41-52 below are used nowhere else. Real motions: the paper's test splits
# (config/splits/kitti.yaml: drives 05 07 10; config/splits/euroc.yaml: V2_02), prefixes
# only to keep the whole comparison within about 10 min on 2 cores.
name: learned_test
description: >-
  Held-out test sequences for the learned front end: simulated car / MAV / hand-held in unseen worlds
  and the real-motion test drives KITTI 05, 07, 10 and the flight EuRoC V2_02 (rendered in unseen
  worlds), clean and under the vision and all presets; the paper's per-frame metric with constant
  velocity, gyro integration and IMU dead reckoning as baselines.
initialization: ground-truth
seeds: [1, 2, 3]
datasets:
  - {name: car, kind: simulated, profile: car, seed: 41, duration_s: 20, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 42, duration_s: 20, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 43, duration_s: 30, resolution: 256x128}
  # Paths relative to this file: the shared data folder beside the checkout. Skipped with a
  # note when it is absent.
  - {name: kitti05, kind: real_motion, profile: car, trajectory: ../../../shared/data/kitti_odometry_poses/05.txt,
     times: ../../../shared/data/kitti_odometry_poses/times_05.txt, max_frames: 300, resolution: 320x96, seed: 45,
     optional: true}
  - {name: kitti07, kind: real_motion, profile: car, trajectory: ../../../shared/data/kitti_odometry_poses/07.txt,
     times: ../../../shared/data/kitti_odometry_poses/times_07.txt, max_frames: 300, resolution: 320x96, seed: 47,
     optional: true}
  - {name: kitti10, kind: real_motion, profile: car, trajectory: ../../../shared/data/kitti_odometry_poses/10.txt,
     times: ../../../shared/data/kitti_odometry_poses/times_10.txt, max_frames: 300, resolution: 320x96, seed: 50,
     optional: true}
  - {name: euroc_v202, kind: real_motion, profile: mav, trajectory: ../../../shared/data/euroc/V2_02_medium_imu_gt,
     max_frames: 400, resolution: 256x160, seed: 52, optional: true}
conditions:
  - normal
  - vision
  - all
# Without libtorch the neural-* names are not registered: they become Fail rows saying so.
unregistered_estimators: fail
estimators:
  - neural-vo
  - neural-direct
  - neural-soft
  - neural-hard
  - imu-dead-reckoning
  - msckf
  - optimizer-classical
  - hybrid-direct
  - hybrid-soft
  - hybrid-hard
metrics:
  alignment: posyaw
  kitti_lengths: [10, 20, 40]
  rpe_deltas: [1, 10]
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 0.5
