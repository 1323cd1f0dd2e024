# ssf::pipeline — estimators by name (the registry every program uses: the CLI, the
# benchmarks, the examples) and a read sequence as estimator and runner input. In a
# libtorch build it registers the learned and hybrid estimators from ssf::learned.
ssf_add_library(NAME pipeline
  SOURCES
    src/estimator_registry.cpp
    src/estimator_parts.cpp
    src/classical_estimators.cpp
    src/ground_truth_state.cpp
    src/sequence_input.cpp
  LINK_PUBLIC ssf::estimator ssf::datasets nlohmann_json::nlohmann_json
  LINK_PRIVATE ssf::optimizer ssf::frontends ssf::evaluation)
if(SSF_WITH_TORCH)
  target_sources(ssf_pipeline PRIVATE src/learned_estimators.cpp src/shipped_models.cpp)
  target_link_libraries(ssf_pipeline PRIVATE ssf::learned)
  target_compile_definitions(ssf_pipeline PRIVATE SSF_PIPELINE_WITH_LEARNED)
  # Shipped weights: the source tree's learned/models, then the configured install's.
  set_property(SOURCE src/shipped_models.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    SSF_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/learned/models"
    SSF_INSTALLED_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/ssf/models")
endif()
