# ssf::degradations — the seven sensor degradations of Chen et al. (CVPR 2019),
# seeded and labelled, applied on the fly to a Sequence or written as a dataset.
ssf_add_library(NAME degradations
  SOURCES
    src/labels.cpp
    src/degradation_config.cpp
    src/degradation_config_yaml.cpp
    src/degradation_plan.cpp
    src/image_degradations.cpp
    src/imu_degradations.cpp
    src/degraded_sequence.cpp
  LINK_PUBLIC ssf::datasets opencv_core
  LINK_PRIVATE opencv_imgproc yaml-cpp)
