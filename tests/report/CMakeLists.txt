# report tests: tables, base64, gnuplot rendering (skipped without gnuplot), writers.
ssf_add_gtest(NAME report_test
  SOURCES report_test.cpp example_report_test.cpp
  LINK ssf::report
  LABELS report unit)

# The paper-style comparison report (report/comparison_report.h) from hand-made results.
ssf_add_gtest(NAME report_comparison_test
  SOURCES comparison_report_test.cpp
  LINK ssf::report
  LABELS report unit)

# The per-frame relative pose error table with baselines (comparison_frame_table.cpp).
ssf_add_gtest(NAME report_frame_table_test
  SOURCES comparison_frame_table_test.cpp
  LINK ssf::report
  LABELS report unit)

# Headline, robustness curves, estimator styles, robust axes and the speed table.
ssf_add_gtest(NAME report_headline_test
  SOURCES comparison_headline_test.cpp
  LINK ssf::report
  LABELS report unit)
