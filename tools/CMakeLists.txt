# The `ssf` command line. One file per subcommand (ssf/command_<name>.cpp).
add_executable(ssf
  ssf/main.cpp
  ssf/progress.cpp
  ssf/command_inspect.cpp
  ssf/command_simulate.cpp
  ssf/command_degrade.cpp
  ssf/command_evaluate.cpp
  ssf/command_run.cpp
  ssf/estimator_factory.cpp
  ssf/ground_truth_lookup.cpp
)
target_link_libraries(ssf PRIVATE ssf::datasets CLI11::CLI11 nlohmann_json::nlohmann_json ssf_warnings)
target_link_libraries(ssf PRIVATE ssf::evaluation ssf::report ssf::degradations)
target_link_libraries(ssf PRIVATE ssf::simulator)
target_link_libraries(ssf PRIVATE ssf::estimator ssf::frontends)
# Where `ssf simulate` finds config/simulator/<profile>.yaml unless $SSF_CONFIG_DIR says otherwise.
set_source_files_properties(ssf/command_simulate.cpp PROPERTIES
  COMPILE_DEFINITIONS SSF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
install(TARGETS ssf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
