# CLI tests

# `ssf inspect` run as a process (the binary's path is compiled in).
ssf_add_gtest(NAME tools_cli_inspect_test
  SOURCES cli_inspect_test.cpp
  LINK nlohmann_json::nlohmann_json
  LABELS tools cli)
target_compile_definitions(tools_cli_inspect_test PRIVATE SSF_CLI_PATH="$<TARGET_FILE:ssf>")
add_dependencies(tools_cli_inspect_test ssf)
