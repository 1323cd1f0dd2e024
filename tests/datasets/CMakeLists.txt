# datasets tests

ssf_add_gtest(NAME datasets_trajectory_test
  SOURCES trajectory_test.cpp
  LINK ssf::datasets
  LABELS datasets unit)

ssf_add_gtest(NAME datasets_kitti_raw_test
  SOURCES kitti_raw_test.cpp
  LINK ssf::datasets
  LABELS datasets unit)

# EuRoC ASL reader/writer, sensor.yaml, stream statistics (small fixtures in temp folders).
ssf_add_gtest(NAME datasets_euroc_test
  SOURCES euroc_reader_test.cpp euroc_writer_test.cpp sensor_yaml_test.cpp sequence_stats_test.cpp
          input_limits_test.cpp
  LINK ssf::datasets opencv_core opencv_imgcodecs
  LABELS datasets unit)

# The same on the real EuRoC excerpts in ../shared/data (skips when absent).
ssf_add_gtest(NAME datasets_real_data_euroc_test
  SOURCES real_data_euroc_test.cpp
  LINK ssf::datasets opencv_core
  LABELS datasets real_data)

ssf_add_gtest(NAME datasets_csv_reader_test
  SOURCES csv_reader_test.cpp
  LINK ssf::datasets
  LABELS datasets unit)

# The grayscale PNG fast path against OpenCV's decoder (an independent zlib encoder
# writes every filter type).
find_package(ZLIB REQUIRED)
ssf_add_gtest(NAME datasets_gray_png_test
  SOURCES gray_png_test.cpp
  LINK ssf::datasets opencv_core opencv_imgcodecs opencv_imgproc ZLIB::ZLIB
  LABELS datasets unit)
