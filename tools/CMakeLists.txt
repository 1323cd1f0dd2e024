# The `ssf` command line. One file per subcommand (ssf/command_<name>.cpp).
add_executable(ssf
  ssf/main.cpp
  ssf/progress.cpp
  ssf/cli_values.cpp
  ssf/command_inspect.cpp
  ssf/inspect_decode.cpp
  ssf/command_simulate.cpp
  ssf/command_degrade.cpp
  ssf/command_evaluate.cpp
  ssf/command_run.cpp
  ssf/command_masks.cpp
)
# ssf compare: a shell over ssf::experiment (experiment/), which also holds the run
# pipeline `ssf run` uses.
target_sources(ssf PRIVATE
  ssf/command_compare.cpp
  ssf/compare_console.cpp
  ssf/compare_source.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_experiment.cpp)
# config/experiments/default.yaml compiled in (regenerated when the file changes).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/default_experiment.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/config/experiments/default.yaml
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/default_experiment.cpp -DFUNCTION=embeddedDefaultExperimentYaml
          -P ${CMAKE_CURRENT_SOURCE_DIR}/ssf/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/config/experiments/default.yaml ${CMAKE_CURRENT_SOURCE_DIR}/ssf/embed_text.cmake
  COMMENT "Embedding the default experiment")
target_link_libraries(ssf PRIVATE ssf::datasets CLI11::CLI11 nlohmann_json::nlohmann_json ssf_warnings)
target_link_libraries(ssf PRIVATE ssf::evaluation ssf::report ssf::degradations)
target_link_libraries(ssf PRIVATE ssf::simulator)
target_link_libraries(ssf PRIVATE ssf::estimator ssf::frontends)
target_link_libraries(ssf PRIVATE ssf::optimizer ssf::pipeline ssf::experiment)
# Where `ssf simulate` finds config/simulator/<profile>.yaml unless $SSF_CONFIG_DIR says otherwise.
set_source_files_properties(ssf/command_simulate.cpp PROPERTIES
  COMPILE_DEFINITIONS SSF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
install(TARGETS ssf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# ssf train and the neural-* estimators (learned/, libtorch), only with SSF_WITH_TORCH.
if(SSF_WITH_TORCH)
  target_sources(ssf PRIVATE ssf/command_train.cpp)
  target_sources(ssf PRIVATE ssf/command_pretrain_flow.cpp)
  target_link_libraries(ssf PRIVATE ssf::learned)
  target_compile_definitions(ssf PRIVATE SSF_HAVE_TORCH)
  set_source_files_properties(ssf/command_train.cpp PROPERTIES
    COMPILE_DEFINITIONS SSF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
