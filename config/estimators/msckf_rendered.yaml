# MSCKF settings for the rendered simulator sequences (256x128, tools/msckf_figures.sh):
# first-estimate Jacobians off and a 20-clone window. Measured on 60 s seed-1 sequences
# with ground-truth start (t_rel over 10-80 % of the path): MAV 1.43 %, car 2.63 %,
# handheld 5.15 %; the built-in defaults (FEJ on, 11 clones) give 1.81 %, 2.34 %, 2.76 %,
# so neither is best everywhere. (Both measured before the KLT anchor refinement and the
# 0.7 px feature noise; with those the built-in defaults give MAV 0.71 %, car 0.95 %,
# handheld 1.87 % and are the figures' setting.) Keys: estimator/include/ssf/estimator/msckf_config.h.
# Use: ssf run -e msckf DATASET --estimator-config config/estimators/msckf_rendered.yaml ...
msckf:
  first_estimate_jacobians: false
  max_clones: 20
  # Slow-drift detection (estimator/include/ssf/estimator/msckf_options.h,
  # MsckfConsistencyOptions; the built-in defaults shown). Over a sliding window the
  # visual updates' pooled NIS is tested against chi-square(dof) (absolute) and against
  # max_nis_ratio x the run's own median NIS/dof (relative: the 0.7 px pixel noise is
  # conservative, so healthy windows sit at NIS/dof 0.02-0.06); the gate's rejected
  # share is tested against max_rejected_share. A firing test is a failure ("slow
  # drift: ...") followed by re-initialization. Clean 60 s rendered runs: largest window
  # 1.5-1.9x the median (no failure); the `all` preset's drifting runs: 4-8x.
  # consistency:
  #   enabled: true
  #   window_s: 5.0                  # s
  #   min_dof: 50
  #   nis_false_alarm: 1.0e-6        # per window, absolute test
  #   max_nis_ratio: 4.0             # 0: relative test off
  #   min_reference_frames: 100
  #   max_rejected_share: 0.5        # 1: off
  #   min_gated: 50
  #   reinit_velocity_std_mps: 1.0   # added velocity std at the re-initialization
  # Zero-velocity updates (estimator/include/ssf/estimator/zero_velocity_detector.h,
  # ZeroVelocityOptions; the built-in defaults shown). A frame is still when the IMU
  # since the previous frame is consistent with rest (chi-square test on gyro - bias and
  # accel - bias - gravity, variances from imu_noise times imu_noise_multiplier plus the
  # bias/attitude covariance) AND the median feature displacement from the previous
  # frame is below max_disparity_px (the IMU alone cannot tell rest from constant
  # velocity). A still frame gets v_W = 0 (and mean gyro = gyro bias) instead of a clone
  # and a visual update; counted as the diagnostics' zero_velocity_frames. By default
  # only at the start (until the first moving frame after each start): the grounded real
  # MAV vibrates ~30x above its noise model, and an IMU vote that loose fires falsely in
  # flight (simulated 20 s MAV, always on: 17 false still frames, ATE 0.3 -> 21 m).
  # zero_velocity:
  #   enabled: true
  #   imu_noise_multiplier: 30.0     # vibration at rest above the sensor noise
  #   chi2_confidence: 0.99
  #   chi2_multiplier: 1.0           # 0: IMU vote off (image only)
  #   min_imu_samples: 3
  #   max_disparity_px: 1.0          # 0: image vote off (IMU only)
  #   min_common_features: 10
  #   max_speed_mps: 0.5             # never still above this estimated speed
  #   update_gyro_bias: false
  #   velocity_noise_multiplier: 1.0
  #   only_at_start: true            # false: at every stop (set imu_noise_multiplier to the platform's vibration)
  #   disparity_from_last_frame: true  # false: against the last moving frame (slow creep accumulates)
