# Preset "vision": occlusion, blur + noise and missing images at 10 % each (Chen et al.,
# CVPR 2019). Same values as the built-in preset (ssf degrade --preset vision); a test checks it.
# Form and units: config/degradations/README.md.
seed: 0
reference_width: 512    # px; sizes below are given at this resolution, scaled per axis
reference_height: 256   # px
occlusion:
  probability: 0.10     # chance an event starts at a frame
  duration_frames: 1    # frames one event covers
  patch_width: 128      # px at the reference resolution
  patch_height: 128     # px
  fill_value: 0         # grey level
blur_noise:
  probability: 0.10
  duration_frames: 1
  sigma_px: 15.0        # Gaussian sigma, px at the reference resolution
  salt_pepper_fraction: 0.05   # fraction of pixels set to 0 or 255 after the blur
missing_image:
  probability: 0.10
  duration_frames: 1
imu_noise_bias:
  probability: 0.0
  duration_frames: 1    # inter-frame IMU windows one event covers
  accel_noise_std: 0.5  # m/s^2 white noise per sample and axis
  gyro_bias: 0.05       # rad/s, norm of the constant bias (random direction per event)
missing_imu:
  probability: 0.0
  duration_frames: 1
spatial_misalignment:
  probability: 0.0
  duration_frames: 1
  min_angle_deg: 0.0    # deg
  max_angle_deg: 10.0   # deg, random axis
temporal_misalignment:
  probability: 0.0
  duration_frames: 1
  min_shift_s: 0.01     # s, |shift|
  max_shift_s: 0.05     # s, |shift|; sign random
