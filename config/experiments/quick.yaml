# A small experiment for tests and a first look (about a minute on 2 cores):
# short car and MAV sequences, clean, one kind alone and `all`, two seeds.
name: quick
description: Short simulated car and MAV sequences; a smoke test of the whole comparison.
initialization: ground-truth
seeds: [1, 2]
single_kind_probability: 0.2
datasets:
  - {name: car, kind: simulated, profile: car, seed: 7001, duration_s: 8, resolution: 192x96}
  - {name: mav, kind: simulated, profile: mav, seed: 7002, duration_s: 5, resolution: 192x96}
conditions:
  - normal
  - all
  - {name: missing_image, profiles: [car]}
# A small robustness sweep: rate 0 and 0.2 share the normal / missing_image runs.
sweeps:
  - {name: missing_rate, kind: missing_image, rates: [0, 0.2, 0.4], datasets: [car]}
# `fail` keeps listed names this build lacks as Fail rows (tests check the reason).
unregistered_estimators: fail
estimators:
  - msckf
  - imu-dead-reckoning
  - neural-soft
metrics:
  alignment: posyaw
  kitti_lengths: [5, 10]
  rpe_deltas: [1]
