// Builds estimators by name from the installed package (ssf::pipeline) and runs each on
// a dataset folder from its ground-truth start, printing the final position error.
//   ssf_estimators_by_name DATASET MSCKF_YAML
#include <iostream>
#include <stdexcept>
#include <string>

#include "ssf/datasets/dataset.h"
#include "ssf/pipeline/estimator_registry.h"
#include "ssf/pipeline/sequence_input.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ssf_estimators_by_name DATASET MSCKF_YAML\n";
    return 2;
  }
  try {
    const ssf::Sequence sequence = ssf::readDataset(argv[1]);
    const ssf::RunnerInput input = ssf::runnerInput(sequence);
    ssf::RunnerOptions options;
    options.initialize_from_ground_truth = true;
    for (const std::string name : {"hybrid-soft", "optimizer-classical", "msckf"}) {
      ssf::EstimatorRequest request;
      request.name = name;
      if (name == "msckf") request.estimator_config = argv[2];  // its `msckf:` section
      const ssf::BuiltEstimator built = ssf::makeEstimator(request, ssf::rigCalibration(sequence));
      const ssf::RunResult run = ssf::runEstimator(*built.estimator, input, options);
      if (run.trajectory.empty()) throw std::runtime_error(name + " wrote no pose");
      const ssf::StampedPose& last = run.trajectory.back();
      const double error = (last.T_W_B.translation() - input.ground_truth_state(last.t_ns)->p_W_B).norm();
      std::cout << name << ": " << run.trajectory.size() << " poses, " << run.diagnostics.failures.size()
                << " failures, final position error " << error << " m\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
