// sigmaplan-eval: the Monte Carlo comparison of prediction variants
// (docs/ALGORITHM.md §5): N episodes per variant with paired seeds, run on
// worker threads, summarised as a markdown table; optionally the per-step CSV
// and plots.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "planner/params.h"
#include "services/tools/cli.h"
#include "services/tools/output.h"
#include "services/tools/report.h"
#include "simulator/episode.h"

namespace sigmaplan::tools {
namespace {

constexpr char kProgram[] = "sigmaplan-eval";

int DefaultJobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

FlagParser MakeParser() {
  FlagParser p(kProgram,
               "Monte Carlo comparison of prediction variants: episode e of every variant uses "
               "seed = seed-base + e\n(paired comparison; of a scenario family, its instance of "
               "that seed). Prints a markdown summary\ntable (violations, minimum distances, "
               "costs, time to goal, planner time; bands are mean ± 1.96·std\nover episodes).",
               {"sigmaplan-eval --scenario deploy/config/case1_paper.pbtxt "
                "--variants ecut-aware,ecut-mean,ecut-unaware,mc-20,const-velocity "
                "--episodes 50 --out-dir out/eval --plots"});
  p.Add({"scenario", "FILE", "scenario file (text-format protobuf, idl/config/scenario.proto)", "",
         true});
  p.Add({"variants", "V1,V2,...",
         "comma-separated prediction variants: ecut-aware, ecut-mean, ecut-unaware, mc-K, "
         "const-velocity",
         "", true});
  p.Add({"episodes", "N", "episodes per variant (1 to 1000000)", "", true});
  p.Add({"seed-base", "S", "seed of episode 0; episode e uses S + e", "1", false});
  p.Add({"jobs", "J", "worker threads (1 to 1024)",
         "hardware threads, here " + std::to_string(DefaultJobs()), false});
  p.Add({"out-dir", "DIR", "write DIR/steps.csv (every step of every episode) and DIR/summary.md",
         "none", false});
  p.Add({"plots", "", "run deploy/plots/plot_eval.py DIR/steps.csv DIR (needs --out-dir)", "",
         false});
  p.Add({"instances-dir", "DIR",
         "write the instance of every episode of a scenario family as DIR/SEED.pbtxt (a scenario "
         "file that replays it)",
         "none", false});
  return p;
}

struct EpisodeSlot {
  EpisodeSummary summary;
  std::vector<StepMetrics> steps;  ///< without the agent positions
};

int Main(int argc, const char* const* argv) {
  const auto start = std::chrono::steady_clock::now();
  const FlagParser parser = MakeParser();
  const ParsedFlags flags = parser.Parse(argc, argv);
  if (flags.help()) {
    std::cout << parser.Usage();
    return 0;
  }
  const std::string out_dir = flags.Get("out-dir");
  if (flags.Has("plots") && out_dir.empty()) throw UsageError("--plots needs --out-dir DIR");
  const std::vector<PredictionConfig> variants =
      ParseVariantList(flags.Get("variants"), "--variants");
  const int episodes = static_cast<int>(ParseInt(flags.Get("episodes"), "--episodes", 1, 1000000));
  const std::uint64_t seed_base = ParseUint64(flags.Get("seed-base", "1"), "--seed-base");
  if (seed_base >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(episodes - 1)) {
    throw UsageError("--seed-base: seed-base + episodes - 1 overflows 2^64-1");
  }
  const int requested_jobs = flags.Has("jobs")
                                 ? static_cast<int>(ParseInt(flags.Get("jobs"), "--jobs", 1, 1024))
                                 : DefaultJobs();
  const std::string scenario_path = flags.Get("scenario");
  const ScenarioFile scenario_file(scenario_path);
  // A family's first instance: its groups and values checked before any
  // work starts (the workers draw every episode's own).
  const Scenario scenario = LoadValidScenario(scenario_file, seed_base);
  const bool family = scenario_file.is_family();
  const std::string instances_dir = flags.Get("instances-dir");
  if (flags.Has("instances-dir")) {
    if (!family) {
      throw UsageError("--instances-dir: " + scenario_path +
                       " is no scenario family (no crowd or random_obstacles groups): it is "
                       "its own instance");
    }
    EnsureOutputDir(instances_dir, "--instances-dir");
    for (int e = 0; e < episodes; ++e) {
      const std::uint64_t seed = seed_base + static_cast<std::uint64_t>(e);
      WriteTextFile(instances_dir + "/" + std::to_string(seed) + ".pbtxt",
                    scenario_file.InstanceText(seed));
    }
    std::cerr << kProgram << ": wrote " << episodes << " instances to " << instances_dir << "\n";
  }
  if (!out_dir.empty()) EnsureOutputDir(out_dir, "--out-dir");
  if (flags.Has("plots")) PlotScriptPath("plot_eval.py");

  // Episode-major job order: every variant progresses together, so the ETA
  // is fair when variants differ in cost.
  const int num_variants = static_cast<int>(variants.size());
  const int total = num_variants * episodes;
  const int jobs = std::min(requested_jobs, total);
  std::vector<EpisodeSlot> slots(static_cast<std::size_t>(total));
  auto slot_of = [&](int v, int e) -> EpisodeSlot& {
    return slots[static_cast<std::size_t>(v) * episodes + e];
  };

  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  ProgressBar progress(total, std::cerr);
  progress.Start();
  auto worker = [&] {
    while (!failed.load()) {
      const int k = next.fetch_add(1);
      if (k >= total) return;
      const int e = k / num_variants;
      const int v = k % num_variants;
      try {
        EpisodeOptions options;
        options.prediction = variants[static_cast<std::size_t>(v)];
        options.seed = seed_base + static_cast<std::uint64_t>(e);
        // A family's instance of the episode's seed, drawn again for every
        // variant (the same instance: paired).
        std::optional<Scenario> instance;
        if (family && e > 0) instance = LoadValidScenario(scenario_file, options.seed);
        EpisodeResult result = RunEpisode(instance ? *instance : scenario, options);
        EpisodeSlot& slot = slot_of(v, e);
        slot.summary = result.summary;
        slot.steps = std::move(result.steps);
        for (StepMetrics& m : slot.steps) {
          m.agents = {};
          m.agent_ids = {};
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
        return;
      }
      progress.Tick();
    }
  };
  std::vector<std::thread> threads;
  try {
    for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  } catch (const std::system_error&) {
    // Could not start every thread: the ones running share the work.
  }
  if (threads.empty()) worker();
  for (std::thread& t : threads) t.join();
  progress.Finish();
  if (error) std::rethrow_exception(error);

  std::vector<VariantStats> stats;
  for (int v = 0; v < num_variants; ++v) {
    std::vector<EpisodeSummary> summaries;
    summaries.reserve(static_cast<std::size_t>(episodes));
    for (int e = 0; e < episodes; ++e) summaries.push_back(slot_of(v, e).summary);
    stats.push_back(Aggregate(VariantName(variants[static_cast<std::size_t>(v)]), summaries));
  }
  EvalInfo info;
  info.scenario_name = scenario.name;
  info.scenario_path = scenario_path;
  info.episodes = episodes;
  info.seed_base = seed_base;
  info.jobs = jobs;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.command_line = JoinCommandLine(argc, argv);
  if (family) info.family = scenario_file.family_name();
  const std::string summary = FormatEvalSummary(info, stats);
  std::cout << summary << std::flush;

  if (!out_dir.empty()) {
    std::ostringstream csv;
    csv << kEvalCsvHeader << "\n";
    for (int v = 0; v < num_variants; ++v) {
      for (int e = 0; e < episodes; ++e) {
        WriteEvalCsvRows(csv, stats[static_cast<std::size_t>(v)].variant, e,
                         seed_base + static_cast<std::uint64_t>(e), slot_of(v, e).steps);
      }
    }
    const std::string csv_path = out_dir + "/steps.csv";
    WriteTextFile(csv_path, csv.str());
    WriteTextFile(out_dir + "/summary.md", summary);
    std::cerr << kProgram << ": wrote " << csv_path << " and " << out_dir << "/summary.md\n";
    if (flags.Has("plots")) {
      RunPlotScript("plot_eval.py", {csv_path, out_dir});
      for (const std::string& png :
           ExistingFiles({out_dir + "/eval_cost.png", out_dir + "/eval_min_agent.png",
                          out_dir + "/eval_min_obstacle.png", out_dir + "/eval_all.png"})) {
        std::cerr << kProgram << ": plot " << png << "\n";
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace sigmaplan::tools

int main(int argc, char** argv) {
  return sigmaplan::tools::RunTool(sigmaplan::tools::kProgram,
                                   [&] { return sigmaplan::tools::Main(argc, argv); });
}
