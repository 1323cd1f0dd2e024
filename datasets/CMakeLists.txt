# ssf::datasets — readers and writers: EuRoC ASL, KITTI raw, trajectory files.
ssf_add_library(NAME datasets
  SOURCES
    src/camera_stream.cpp
    src/csv_reader.cpp
    src/atomic_output.cpp
  LINK_PUBLIC ssf::estimator opencv_core
  LINK_PRIVATE opencv_imgcodecs yaml-cpp)
