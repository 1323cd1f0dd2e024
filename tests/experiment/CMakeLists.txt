# ssf::experiment, the comparison engine behind `ssf compare`, without the CLI.
ssf_add_gtest(NAME experiment_yaml_test
  SOURCES experiment_yaml_test.cpp
  LINK ssf::experiment
  LABELS experiment unit)

# config/experiments/learned_test.yaml: parses, held-out worlds, the paper's test splits.
ssf_add_gtest(NAME experiment_learned_test_experiment_test
  SOURCES learned_test_experiment_test.cpp
  LINK ssf::experiment
  LABELS experiment unit)

# Grid expansion, cache keys, the Fail rules, scoring, one cell, --shard K/N and several
# starts (`initialization: [..]`, its report input), on in-memory sequences
# (synthetic_grid.h): nothing rendered, no estimator run.
foreach(name grid run_key fail_rules scoring run_cell shard starts starts_report)
  ssf_add_gtest(NAME experiment_${name}_test
    SOURCES ${name}_test.cpp
    LINK ssf::experiment
    LABELS experiment unit)
endforeach()
