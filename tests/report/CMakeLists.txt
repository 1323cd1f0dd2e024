# report tests: tables, base64, gnuplot rendering (skipped without gnuplot), writers.
ssf_add_gtest(NAME report_test
  SOURCES report_test.cpp example_report_test.cpp
  LINK ssf::report
  LABELS report unit)
