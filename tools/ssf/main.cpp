// ssf — command line entry point. The only place that turns errors into exit codes.
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "ssf/estimator/input_error.h"

int main(int argc, char** argv) {
  CLI::App app{"ssf: selective sensor fusion for visual-inertial odometry"};
  app.require_subcommand(1);
  const std::vector<ssf::cli::Command> commands = {
      ssf::cli::registerInspect(app),
      ssf::cli::registerSimulate(app),
      ssf::cli::registerDegrade(app),
      ssf::cli::registerEvaluate(app),
      ssf::cli::registerRun(app),
      ssf::cli::registerMasks(app),
      ssf::cli::registerCompare(app),
#ifdef SSF_HAVE_TORCH
      ssf::cli::registerTrain(app),  // learned/ (libtorch)
      ssf::cli::registerPretrainFlow(app),  // learned/ flow pretraining (libtorch)
#endif

  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    std::cerr << "ssf: no subcommand\n";
    return 2;
  } catch (const ssf::InputError& e) {
    std::cerr << "ssf: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ssf: error: " << e.what() << "\n";
    return 1;
  }
}
