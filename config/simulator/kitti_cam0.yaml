# KITTI odometry cam0 (left grayscale, rectified) as a Kalibr/EuRoC sensor.yaml: default
# camera of 'ssf simulate --trajectory POSES.txt --times TIMES.txt'. B is the OXTS RT3003
# IMU (x forward, y left, z up), so T_BS = T_imu_cam0 =
#   inverse(R_rect_00 * T_cam0_velo * T_velo_imu)
# from the 2011_09_30 calibration (odometry 04-10; 00-02 use 2011_10_03, within a few
# cm and 0.1 deg): calib_imu_to_velo R = [9.999976e-01 7.553071e-04 -2.035826e-03;
# -7.854027e-04 9.998898e-01 -1.482298e-02; 2.024406e-03 1.482454e-02 9.998881e-01],
# T = [-8.086759e-01 3.195559e-01 -7.997231e-01]; calib_velo_to_cam R = [7.027555e-03
# -9.999753e-01 2.599616e-05; -2.254837e-03 -4.184312e-05 -9.999975e-01; 9.999728e-01
# 7.027479e-03 -2.255075e-03], T = [-7.137748e-03 -7.482656e-02 -3.336324e-01];
# R_rect_00 = [9.999280e-01 8.085985e-03 -8.866797e-03; -8.123205e-03 9.999583e-01
# -4.169750e-03; 8.832711e-03 4.241477e-03 9.999520e-01]. The camera sits 1.14 m ahead,
# 0.31 m right and 0.73 m above the IMU. Edit T_BS to mount the IMU elsewhere.
# Intrinsics: KITTI odometry P0 (1241x376, fx = fy = 718.856, cx 607.1928, cy 185.2157), rectified: no distortion.
sensor_type: camera
comment: KITTI cam0 (rectified) with the OXTS IMU as body
T_BS:
  cols: 4
  rows: 4
  data: [-0.001088634793, -0.00851207209, 0.9999631791, 1.143898706,
         -0.9999763742, -0.006777672232, -0.001146343317, -0.3127184713,
         0.006787180429, -0.9999408021, -0.008504492576, 0.7265460455,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 10
resolution: [1241, 376]
camera_model: pinhole
intrinsics: [718.856, 718.856, 607.1928, 185.2157]
distortion_model: none
distortion_coefficients: []
