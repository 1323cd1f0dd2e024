# Car profile (KITTI-like): planar drive along a street canyon. Every key is optional
# except `profile`; missing keys keep the built-in value shown here.
# Units: SI; angles in degrees where the key says _deg. See simulator/README.md.
profile: car
seed: 1
duration_s: 60.0
still_start_s: 0.0               # rest this long at the first pose, then ease in over 1 s (1-2 s for --init static) [s]
start_time_s: 1000000000.0
camera:
  width: 256
  height: 128
  horizontal_fov_deg: 80.0
  distortion_model: none
  distortion_coefficients: []
  rate_hz: 10.0
  position_B: [0.3, 0.0, 0.65]    # camera 1.65 m above the road (IMU at 1.0 m)
  rpy_deg: [0.0, 0.0, 0.0]
  time_offset_ns: 0
  color: false
imu:
  rate_hz: 100.0
  gyroscope_noise_density: 1.6968e-04
  gyroscope_random_walk: 1.9393e-05
  accelerometer_noise_density: 2.0000e-03
  accelerometer_random_walk: 3.0000e-03
  gyro_bias_initial_std: 0.0
  accel_bias_initial_std: 0.0
  add_noise: true
render:
  supersampling: 2
  max_distance_m: 500.0
  light_dir_W: [0.4, 0.25, 0.88]
  ambient: 0.45
  diffuse: 0.55
  sky_horizon: 0.85
  sky_zenith: 0.65
  haze_distance_m: 300.0
  exposure: 1.0
  exposure_variation: 0.0
  exposure_period_s: 20.0
  gamma: 1.6
  pixel_noise_std: 0.8
car:
  speed_min_mps: 5.0              # cruise speed range per street
  speed_max_mps: 15.0
  accel_max_mps2: 2.0
  decel_max_mps2: 3.0
  lateral_accel_max_mps2: 3.0     # turn speed = sqrt(this * turn_radius_m)
  turn_radius_m: 14.0
  stop_probability: 0.3           # per street
  stop_duration_min_s: 2.0
  stop_duration_max_s: 5.0
  pitch_per_accel: 0.008          # [rad per m/s^2]
  roll_per_lateral_accel: 0.01    # [rad per m/s^2]
  road_roughness_rad: 0.003
  imu_height_m: 1.0
  block_length_min_m: 70.0
  block_length_max_m: 180.0
  street_half_width_m: 9.0
  building_height_min_m: 6.0
  building_height_max_m: 30.0
  knot_spacing_s: 0.1
