# ssf::datasets — readers and writers: EuRoC ASL, KITTI raw, trajectory files.
ssf_add_library(NAME datasets
  SOURCES
    src/camera_stream.cpp
    src/gray_png.cpp
    src/csv_reader.cpp
    src/atomic_output.cpp
    src/trajectory.cpp
    src/kitti_raw.cpp
    src/kitti_raw_oxts.cpp
    src/kitti_raw_calibration.cpp
    src/sensor_yaml.cpp
    src/euroc_reader.cpp
    src/euroc_writer.cpp
    src/sequence_stats.cpp
    src/dataset.cpp
    src/image_view.cpp
    src/imu_limits.cpp
  LINK_PUBLIC ssf::estimator opencv_core
  LINK_PRIVATE opencv_imgcodecs yaml-cpp PkgConfig::libdeflate)
