#pragma once
// Each subcommand adds itself to the CLI11 app and returns the handler main()
// runs when it was chosen. Handlers return the exit code and may throw
// ssf::InputError (main prints it and exits with 2).
#include <functional>

#include <CLI/CLI.hpp>

namespace ssf::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command registerInspect(CLI::App& app);
Command registerSimulate(CLI::App& app);
Command registerDegrade(CLI::App& app);
Command registerEvaluate(CLI::App& app);
Command registerRun(CLI::App& app);
Command registerMasks(CLI::App& app);
Command registerCompare(CLI::App& app);
Command registerTrain(CLI::App& app);  ///< only built with SSF_HAVE_TORCH
Command registerPretrainFlow(CLI::App& app);  ///< only built with SSF_HAVE_TORCH

}  // namespace ssf::cli
