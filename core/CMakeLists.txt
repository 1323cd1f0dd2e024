# ssf::core — the vocabulary every other target shares: time, SO3/SE3, stamped poses,
# images, the feature front-end interface, input errors, the chi-square distribution
# and the one configuration reader every YAML file goes through.
ssf_add_library(NAME core
  SOURCES
    src/time.cpp
    src/input_error.cpp
    src/so3.cpp
    src/se3.cpp
    src/chi_square.cpp
    src/config_reader.cpp

  LINK_PUBLIC Eigen3::Eigen yaml-cpp)
