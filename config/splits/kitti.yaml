# KITTI odometry split of the paper (Chen et al., CVPR 2019; as DeepVO): train on drives
# 00 01 02 04 06 08 09, test on 05 07 10. Paths are relative to the shared data folder
# (../shared/data, or $SSF_SHARED_DATA): the real ground-truth poses (10 Hz cam0 poses)
# and frame times. Render each with
#   ssf simulate --trajectory <data>/<poses> --times <data>/<times> --out DIR
# (spline fit, synthesized 100 Hz IMU, street world; see simulator/README.md).
train:
  - {name: "00", poses: kitti_odometry_poses/00.txt, times: kitti_odometry_poses/times_00.txt}
  - {name: "01", poses: kitti_odometry_poses/01.txt, times: kitti_odometry_poses/times_01.txt}
  - {name: "02", poses: kitti_odometry_poses/02.txt, times: kitti_odometry_poses/times_02.txt}
  - {name: "04", poses: kitti_odometry_poses/04.txt, times: kitti_odometry_poses/times_04.txt}
  - {name: "06", poses: kitti_odometry_poses/06.txt, times: kitti_odometry_poses/times_06.txt}
  - {name: "08", poses: kitti_odometry_poses/08.txt, times: kitti_odometry_poses/times_08.txt}
  - {name: "09", poses: kitti_odometry_poses/09.txt, times: kitti_odometry_poses/times_09.txt}
test:
  - {name: "05", poses: kitti_odometry_poses/05.txt, times: kitti_odometry_poses/times_05.txt}
  - {name: "07", poses: kitti_odometry_poses/07.txt, times: kitti_odometry_poses/times_07.txt}
  - {name: "10", poses: kitti_odometry_poses/10.txt, times: kitti_odometry_poses/times_10.txt}
