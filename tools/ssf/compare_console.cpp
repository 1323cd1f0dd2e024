// `ssf compare`'s console output (see compare_console.h).
#include "compare_console.h"

#include <cstdio>
#include <iostream>
#include <map>

#include "progress.h"

namespace ssf::cli {

namespace {

namespace ex = ssf::experiment;

std::string fixedText(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

}  // namespace

void printStart(const ex::Experiment& x, std::size_t jobs) {
  std::cout << "ssf compare: experiment '" << x.name << "' (" << x.source << "), " << x.datasets.size()
            << " datasets, " << x.conditions.size() << " conditions, " << x.estimators.size() << " estimators, "
            << x.seeds.size() << " seeds, "
            << (x.starts.size() > 1 ? std::to_string(x.starts.size()) + " starts, " : std::string()) << jobs
            << " jobs\n";
  for (const ex::SkippedEstimator& s : x.skipped_estimators) {
    std::cout << "  skipping estimator " << s.name << ": " << s.reason << "\n";
  }
}

std::vector<ex::PreparedDataset> prepareDatasetsPrinting(const ex::Experiment& x, const std::filesystem::path& out,
                                                         std::size_t jobs) {
  std::map<std::size_t, ProgressPrinter> progress;  // one per dataset; the engine calls one at a time
  ex::DatasetObserver observer;
  observer.removed_stale = [](const std::string& name) {
    std::cout << "  removed " << name << " (left by a comparison that was killed)\n";
  };
  observer.rendering = [&](std::size_t i, std::size_t done, std::size_t total) {
    progress.try_emplace(i, "render " + x.datasets[i].name).first->second.update(done, total);
  };
  observer.prepared = [&](std::size_t i, const ex::PreparedDataset& p) {
    std::cout << "  dataset " << x.datasets[i].name << ": "
              << (p.sequence ? (p.generated ? "rendered " : "cached ") + p.folder.string() : "skipped, " + p.skipped_reason)
              << "\n";
  };
  return ex::prepareDatasets(x, out / "datasets", jobs, observer);
}

void executePendingPrinting(ex::RunPlan& plan, const ex::Experiment& x, const std::vector<ex::PreparedDataset>& datasets,
                            std::size_t jobs) {
  ProgressPrinter progress("compare (frames)");
  ex::RunObserver observer;
  observer.frames = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  observer.finished = [&](std::size_t done, std::size_t count, const ex::RunSpec& run, const ex::RunRecord& record) {
    std::cout << "  [" << done << "/" << count << "] " << ex::runLabel(x, run) << ": "
              << (record.ok ? "ok" : "Fail (" + record.reason + ")") << ", " << fixedText(record.wall_time_s, 1)
              << " s\n";
  };
  ex::executePending(plan, x, datasets, jobs, observer);
}

void printPlan(const ex::RunPlan& plan) {
  std::cout << "ssf compare: " << plan.runs.size() << " runs, " << plan.runs.size() - plan.pending.size()
            << " cached or shared, " << plan.pending.size() << " to run\n";
}

void printShardStart(const ex::Shard& shard, const ex::RunPlan& plan) {
  std::cout << "ssf compare: shard " << shard.index << "/" << shard.count << ": " << plan.pending.size()
            << " runs to run here, " << plan.missing.size() << " left to the other shards\n";
}

void printShardDone(const ex::Shard& shard, double seconds, const std::filesystem::path& record,
                    const std::string& report_only) {
  std::cout << "ssf compare: shard " << shard.index << "/" << shard.count << " done in " << fixedText(seconds, 1)
            << " s (" << record.string() << "); once every shard is done: " << report_only << "\n";
}

void printSummary(const ex::RunCounts& counts, double seconds, const report::WrittenReport& written) {
  std::cout << "ssf compare: " << counts.total << " runs (" << counts.cached << " cached, " << counts.failed
            << " Fail) in " << fixedText(seconds, 1) << " s\n"
            << "report: " << written.html.string() << " (" << written.figures.size() << " figures; also "
            << written.markdown.string() << ", " << written.json.string() << ")\n";
}

}  // namespace ssf::cli
