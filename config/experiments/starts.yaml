# Issue 20's check of the estimators' own starts: msckf and optimizer-classical from the
# ground-truth state (benchmarking) and from their own `auto` start (static at rest, else
# dynamic while moving) on a short simulated MAV flight and car drive, clean. The report's
# Starts section gives how and when each started and the ATE of both starts side by side
# (about 2 min on 2 cores).
name: starts
description: >-
  Simulated MAV and car, clean; msckf and optimizer-classical each started from the ground truth
  and by themselves (auto), side by side.
initialization: [ground-truth, auto]
seeds: [1]
datasets:
  - {name: mav, kind: simulated, profile: mav, seed: 2001, duration_s: 10, resolution: 256x128}
  - {name: car, kind: simulated, profile: car, seed: 2002, duration_s: 10, resolution: 256x128}
conditions:
  - normal
estimators:
  - msckf
  - optimizer-classical
