# ssf::experiment — the comparison engine behind `ssf compare`: the experiment YAML, the
# grid of runs (dataset x condition x estimator x seed, sweeps), content-keyed caches of
# datasets and runs, --shard K/N, running one cell, scoring with the Fail rules, the
# per-frame baselines and the report's input; and the run pipeline `ssf run` shares.
# Nothing here prints: progress and results reach the caller through callbacks.
ssf_add_library(NAME experiment
  SOURCES
    src/experiment_yaml.cpp
    src/yaml_context.cpp
    src/dataset_yaml.cpp
    src/condition_yaml.cpp
    src/stable_hash.cpp
    src/shard.cpp
    src/shard_record.cpp
    src/fail_rules.cpp
    src/dataset_key.cpp
    src/render_cache.cpp
    src/real_motion_render.cpp
    src/datasets.cpp
    src/grid.cpp
    src/run_key.cpp
    src/run_cell.cpp
    src/run_plan.cpp
    src/scoring.cpp
    src/baselines.cpp
    src/grid_description.cpp
    src/comparison_input.cpp
    src/timings.cpp
    src/run_pipeline.cpp
    src/texture_check.cpp
  LINK_PUBLIC ssf::pipeline ssf::degradations ssf::evaluation ssf::report ssf::datasets nlohmann_json::nlohmann_json
  LINK_PRIVATE ssf::simulator yaml-cpp opencv_core)
