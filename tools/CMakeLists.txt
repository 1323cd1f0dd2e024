# The `ssf` command line. One file per subcommand (ssf/command_<name>.cpp).
add_executable(ssf
  ssf/main.cpp
  ssf/progress.cpp
)
target_link_libraries(ssf PRIVATE ssf::datasets CLI11::CLI11 ssf_warnings)
install(TARGETS ssf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
