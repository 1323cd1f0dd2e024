# MAV profile (EuRoC-like): agile 3-D flight in a room or hall. Every key is optional
# except `profile`; missing keys keep the built-in value shown here.
# Units: SI; angles in degrees where the key says _deg. See simulator/README.md.
profile: mav
seed: 1
duration_s: 30.0
still_start_s: 0.0               # rest this long at the first pose, then ease in over 1 s (1-2 s for --init static) [s]
start_time_s: 1000000000.0        # timestamp of the first IMU sample [s]
camera:
  width: 256                      # [px] (ssf simulate --resolution overrides)
  height: 128
  horizontal_fov_deg: 90.0
  distortion_model: none          # none | radtan
  distortion_coefficients: []     # radtan: [k1, k2, p1, p2]
  rate_hz: 20.0
  position_B: [0.05, -0.02, 0.0]  # camera centre in the body (IMU) frame [m]
  rpy_deg: [0.0, 0.0, 0.0]        # rotation away from the forward-looking mount [deg]
  time_offset_ns: 0               # td: t_imu = t_cam + td [ns]
  color: false
imu:
  rate_hz: 200.0
  gyroscope_noise_density: 1.6968e-04      # [rad/s/sqrt(Hz)]
  gyroscope_random_walk: 1.9393e-05        # [rad/s^2/sqrt(Hz)]
  accelerometer_noise_density: 2.0000e-03  # [m/s^2/sqrt(Hz)]
  accelerometer_random_walk: 3.0000e-03    # [m/s^3/sqrt(Hz)]
  gyro_bias_initial_std: 0.0               # [rad/s]
  accel_bias_initial_std: 0.0              # [m/s^2]
  add_noise: true
render:
  supersampling: 2                # S x S rays per pixel
  max_distance_m: 100.0
  light_dir_W: [0.3, 0.5, 0.8]    # towards the light
  ambient: 0.55
  diffuse: 0.45
  sky_horizon: 0.85
  sky_zenith: 0.65
  haze_distance_m: 0.0            # 0 = no haze
  exposure: 1.0
  exposure_variation: 0.0         # relative amplitude of the slow gain change
  exposure_period_s: 20.0
  gamma: 1.6
  pixel_noise_std: 0.8            # [DN]
mav:
  speed_max_mps: 2.0
  angular_rate_max_radps: 1.5
  room_size_min_m: 8.0
  room_size_max_m: 16.0
  room_height_min_m: 3.5
  room_height_max_m: 6.0
  furniture_count: 24
  clutter_count: 30
  knot_spacing_s: 0.05
