# Hand-held profile (PennCOSYVIO-like): walking along corridors and open campus. Every
# key is optional except `profile`; missing keys keep the built-in value shown here.
# Units: SI; angles in degrees where the key says _deg. See simulator/README.md.
profile: handheld
seed: 1
duration_s: 60.0
still_start_s: 0.0               # rest this long at the first pose, then ease in over 1 s (1-2 s for --init static) [s]
start_time_s: 1000000000.0
camera:
  width: 256
  height: 128
  horizontal_fov_deg: 85.0
  distortion_model: none
  distortion_coefficients: []
  rate_hz: 10.0
  position_B: [0.02, 0.0, 0.01]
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
  max_distance_m: 300.0
  light_dir_W: [0.4, 0.25, 0.88]
  ambient: 0.45
  diffuse: 0.55
  sky_horizon: 0.85
  sky_zenith: 0.65
  haze_distance_m: 200.0
  exposure: 1.0
  exposure_variation: 0.0
  exposure_period_s: 20.0
  gamma: 1.6
  pixel_noise_std: 0.8
handheld:
  speed_min_mps: 1.0              # walking speed range per leg
  speed_max_mps: 1.5
  step_length_m: 0.7              # step frequency = speed / step length (~1.8 Hz)
  bob_amplitude_m: 0.02
  sway_amplitude_m: 0.025
  rotation_sway_deg: 1.5
  look_around_deg: 8.0
  camera_height_m: 1.4
  turn_radius_m: 1.2
  leg_length_min_m: 10.0
  leg_length_max_m: 30.0
  corridor_probability: 0.6
  corridor_width_m: 3.0
  knot_spacing_s: 0.04
