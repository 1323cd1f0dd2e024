# ssf::report — tables, plots (gnuplot subprocess) and Markdown / self-contained HTML
# reports of evaluations; the comparison tool builds on it.
ssf_add_library(NAME report
  SOURCES
    src/table.cpp
    src/plot.cpp
    src/gnuplot.cpp
    src/writer.cpp
    src/evaluation_report.cpp
    src/estimator_style.cpp
    src/axis_limits.cpp
    src/comparison_tables.cpp
    src/comparison_headline.cpp
    src/comparison_sweep.cpp
    src/comparison_speed.cpp
    src/comparison_figures.cpp
    src/comparison_frame_table.cpp
    src/comparison_starts.cpp
    src/comparison_report.cpp
  LINK_PUBLIC ssf::evaluation nlohmann_json::nlohmann_json
  LINK_PRIVATE ssf::datasets)
