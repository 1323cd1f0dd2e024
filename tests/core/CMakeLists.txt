# core tests: geometry (SO3/SE3) and the configuration reader.
ssf_add_gtest(NAME core_lie_group_test
  SOURCES so3_test.cpp se3_test.cpp
  LINK ssf::core
  LABELS core unit)

ssf_add_gtest(NAME core_config_reader_test
  SOURCES config_reader_test.cpp
  LINK ssf::core
  LABELS core unit)
