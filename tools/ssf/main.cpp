// ssf — command line entry point. The only place that turns errors into exit codes:
// 0 success, 2 any error (a sentence on stderr naming what is wrong).
#include <filesystem>
#include <iostream>
#include <new>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "ssf/core/input_error.h"

namespace {

/// "cannot <what>: <path>: <reason>" from std::filesystem's "filesystem error: ..." text.
std::string describe(const std::filesystem::filesystem_error& e) {
  std::string where = e.path1().string();
  if (!e.path2().empty()) where += " -> " + e.path2().string();
  return (where.empty() ? std::string("a file operation failed") : where) + ": " + e.code().message();
}

}  // namespace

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
    // CLI11 prints the reason (and --help its text); its own codes (105, 106, ...) become 2.
    return app.exit(e) == 0 ? 0 : 2;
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
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "ssf: error: " << describe(e) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "ssf: error: out of memory (is the input far larger than expected?)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ssf: error: " << e.what() << "\n";
    return 2;
  }
}
