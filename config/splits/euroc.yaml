# EuRoC MAV split over the real flights in the shared data folder (../shared/data, or
# $SSF_SHARED_DATA; paths relative to it). Each is a real flight with its real 200 Hz IMU
# and ground truth; render cam0 along it with
#   ssf simulate --trajectory <data>/<path> --out DIR
# The paper (Chen et al., CVPR 2019) tests on MH_04_difficult, which is not in the shared
# folder: users who download it add "euroc/MH_04_difficult" (its ASL folder) to `test`.
# Here V2_02_medium is held out (a medium flight in the room the training set covers least
# often: V2 has two of the six training flights).
train:
  - euroc/V1_01_easy_excerpt
  - euroc/V1_02_medium_imu_gt
  - euroc/V1_03_difficult_imu_gt
  - euroc/V2_01_easy_imu_gt
  - euroc/V2_03_difficult_imu_gt
  - euroc/MH_05_difficult_imu_gt
test:
  - euroc/V2_02_medium_imu_gt
