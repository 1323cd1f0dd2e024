# The learned front end against IMU dead reckoning over long held-out sequences (issue 8:
# "every variant must beat IMU dead reckoning on t_rel"). Dead reckoning starts from the
# true state (ground-truth initialization) and its error grows with time (attitude error
# tilts gravity into the accelerometer: position error ~ t^3), while a network's error
# per frame does not grow; learned_test.yaml's 20-50 s sequences end before the two cross.
# Here the sequences run for minutes: KITTI 05 and 10 whole, EuRoC V2_02 whole, and
# simulated 4-min (car, hand-held) and 2-min (MAV) runs in worlds no training used
# (seeds 44, 46, 48: see learned_test.yaml for the seed map).
#   ssf compare config/experiments/learned_long.yaml --out out/learned_long --jobs 2
name: learned_long
description: >-
  Long held-out sequences: the four network variants against IMU dead reckoning from the true
  start state, clean and under the vision and all presets; t_rel over 50-800 m segments.
initialization: ground-truth
seeds: [1]
datasets:
  - {name: car, kind: simulated, profile: car, seed: 44, duration_s: 240, resolution: 256x128}
  - {name: mav, kind: simulated, profile: mav, seed: 46, duration_s: 120, resolution: 256x128}
  - {name: handheld, kind: simulated, profile: handheld, seed: 48, duration_s: 240, resolution: 256x128}
  - {name: kitti05, kind: real_motion, profile: car, trajectory: ../../../shared/data/kitti_odometry_poses/05.txt,
     times: ../../../shared/data/kitti_odometry_poses/times_05.txt, resolution: 320x96, seed: 45,
     optional: true}
  - {name: kitti10, kind: real_motion, profile: car, trajectory: ../../../shared/data/kitti_odometry_poses/10.txt,
     times: ../../../shared/data/kitti_odometry_poses/times_10.txt, resolution: 320x96, seed: 50,
     optional: true}
  - {name: euroc_v202, kind: real_motion, profile: mav, trajectory: ../../../shared/data/euroc/V2_02_medium_imu_gt,
     resolution: 256x160, seed: 52, optional: true}
conditions:
  - normal
  - vision
  - all
unregistered_estimators: fail
estimators:
  - neural-vo
  - neural-direct
  - neural-soft
  - neural-hard
  - imu-dead-reckoning
metrics:
  alignment: posyaw
  kitti_lengths: [50, 100, 200, 400, 800]
  rpe_deltas: [1, 10]
# Dead reckoning ends kilometres away on the long drives; a Fail there would hide the very
# numbers this experiment is for, so the ATE bound is off (coverage still counts).
failure:
  min_pose_coverage: 0.9
  max_ate_over_path: 1000
