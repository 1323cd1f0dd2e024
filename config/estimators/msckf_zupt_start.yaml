# MSCKF with zero-velocity updates for a stationary start on a real, vibrating platform
# (estimator/include/ssf/estimator/zero_velocity_detector.h). Keys: estimator/include/ssf/estimator/msckf_config.h.
# A MAV on the ground with its rotors running vibrates well above its IMU's white noise:
# on the V1_01 excerpt at rest the IMU statistic is ~30x its chi-square(dof) threshold with
# the sensor's noise densities, ~0.4x at imu_noise_multiplier 30. So loose an IMU vote
# leaves the work to the image vote (median feature displacement < max_disparity_px) and
# is unsafe in flight (simulated 20 s MAV, ground-truth start, always on: 17 false still
# frames, ATE 0.3 -> 21 m), hence only_at_start: ZUPT until the first moving frame.
# The image vote compares consecutive frames: against the last moving frame the KLT
# tracks of the still real camera creep and jump (up to 1.66 px median over 2 s).
# Measured on ../shared/data/euroc/V1_01_easy_excerpt (95 real frames at rest, --init
# static, 75 poses over 3.7 s): largest drift from the first pose 0.307 m without ZUPT,
# 1.2 mm with this file (74 of 75 frames still).
# Use: ssf run -e msckf DATASET --init static --estimator-config config/estimators/msckf_zupt_start.yaml
msckf:
  zero_velocity:
    enabled: true
    imu_noise_multiplier: 30.0
    only_at_start: true
    disparity_from_last_frame: true
