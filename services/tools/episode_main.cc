// sigmaplan-episode: runs one closed-loop episode of a scenario file and prints
// its summary; optionally writes CSVs, plots and a protobuf recording.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "planner/params.h"
#include "services/config/recording.h"
#include "services/tools/cli.h"
#include "services/tools/output.h"
#include "services/tools/report.h"
#include "simulator/episode.h"

namespace sigmaplan::tools {
namespace {

constexpr char kProgram[] = "sigmaplan-episode";
/// Sampled trajectories per step in samples.csv (--animation-data).
constexpr int kAnimationSamples = 20;

FlagParser MakeParser() {
  FlagParser p(kProgram,
               "Runs one episode of a scenario (robot with risk-aware MPPI among simulated "
               "people) and prints a summary:\ngoal reached and time to goal, minimum distances, "
               "violation counts, cumulative cost and Q_c, planner time.",
               {"sigmaplan-episode --scenario deploy/config/case1_paper.pbtxt --variant ecut-mean "
                "--seed 3 --out-dir out/sim --plots"});
  p.Add({"scenario", "FILE", "scenario file (text-format protobuf, idl/config/scenario.proto)", "",
         true});
  p.Add({"variant", "V",
         "prediction variant: ecut-aware, ecut-mean, ecut-unaware, mc-K, const-velocity",
         "the scenario's prediction.variant", false});
  p.Add({"seed", "S",
         "seed of the planner samples and the agents' noise, and of the instance drawn from a "
         "scenario family (0 to 2^64-1)",
         "1", false});
  p.Add({"write-instance", "FILE",
         "write the instance of the scenario family that runs (seed --seed) as a scenario file "
         "that replays it",
         "none", false});
  p.Add({"out-dir", "DIR",
         "write DIR/steps.csv, DIR/agents.csv, DIR/world.csv and, if the scenario has walls or "
         "a map, DIR/walls.csv and DIR/map.txt (its map file)",
         "none", false});
  p.Add(
      {"plots", "", "run deploy/plots/plot_episode.py on --out-dir (needs --out-dir)", "", false});
  p.Add({"animation-data", "",
         "also write each step's forecasts along the plan and 20 sampled trajectories for "
         "deploy/plots/animate_episode.py: forecasts.csv, samples.csv, people.csv, episode.txt "
         "(needs --out-dir)",
         "", false});
  p.Add({"record", "FILE", "write a length-delimited protobuf recording of the episode", "none",
         false});
  p.Add({"quiet", "", "no progress lines on stderr", "", false});
  return p;
}

int Main(int argc, const char* const* argv) {
  const FlagParser parser = MakeParser();
  const ParsedFlags flags = parser.Parse(argc, argv);
  if (flags.help()) {
    std::cout << parser.Usage();
    return 0;
  }
  const std::string out_dir = flags.Get("out-dir");
  if (flags.Has("plots") && out_dir.empty()) throw UsageError("--plots needs --out-dir DIR");
  const bool animation_data = flags.Has("animation-data");
  if (animation_data && out_dir.empty()) {
    throw UsageError("--animation-data needs --out-dir DIR");
  }
  const std::uint64_t seed = ParseUint64(flags.Get("seed", "1"), "--seed");
  std::optional<PredictionConfig> variant_flag;
  if (flags.Has("variant")) variant_flag = ParseVariant(flags.Get("variant"), "--variant");
  const std::string scenario_path = flags.Get("scenario");
  const ScenarioFile scenario_file(scenario_path);
  const Scenario scenario = LoadValidScenario(scenario_file, seed);
  const std::string instance_path = flags.Get("write-instance");
  if (flags.Has("write-instance")) {
    if (!scenario_file.is_family()) {
      throw UsageError("--write-instance: " + scenario_path +
                       " is no scenario family (no crowd or random_obstacles groups): it is "
                       "its own instance");
    }
    // Before the run, so that the instance is there whatever becomes of it.
    WriteTextFile(instance_path, scenario_file.InstanceText(seed));
  }
  EpisodeOptions options;
  options.prediction = variant_flag.value_or(scenario.planner.prediction);
  options.seed = seed;
  options.record_forecasts = animation_data;
  options.recorded_samples = kAnimationSamples;
  const std::string variant = VariantName(options.prediction);
  if (!out_dir.empty()) EnsureOutputDir(out_dir, "--out-dir");
  if (flags.Has("plots")) PlotScriptPath("plot_episode.py");

  // Opened before the run so that a bad path fails at once.
  std::unique_ptr<RecordingWriter> recording;
  if (flags.Has("record")) {
    try {
      recording = std::make_unique<RecordingWriter>(flags.Get("record"));
    } catch (const RecordingError& e) {
      throw UsageError(std::string("--record: ") + e.what());
    }
    recording->WriteHeader(scenario.name, variant, seed, scenario.dt, scenario.obstacles,
                           scenario.planner.cost.goal);
  }

  const bool quiet = flags.Has("quiet");
  const int total_steps = scenario.episode_steps;
  const EpisodeResult result = RunEpisode(scenario, options, [&](const StepMetrics& m) {
    if (recording) recording->WriteStep(m);
    const int done = m.step + 1;
    if (!quiet && (done % 10 == 0 || done == total_steps)) {
      std::cerr << kProgram << ": step " << done << "/" << total_steps << "  t "
                << FormatFixed(m.time, 2) << " s  robot (" << FormatFixed(m.robot.x(), 2) << ", "
                << FormatFixed(m.robot.y(), 2) << ")  cum. cost "
                << FormatFixed(m.cumulative_cost, 2) << "  min agent dist "
                << FormatFixed(m.min_agent_distance, 3) << " m  planner "
                << FormatFixed(m.planner_ms, 1) << " ms\n";
    }
  });
  if (recording) recording->Close();

  EpisodeInfo info{scenario.name, scenario_path, variant, seed, scenario.dt, ""};
  if (scenario_file.is_family()) info.instance = scenario_file.InstanceLabel(seed);
  std::cout << FormatEpisodeSummary(info, result);
  if (!instance_path.empty()) std::cout << "instance file:         " << instance_path << "\n";
  if (recording) std::cout << "recording:             " << recording->path() << "\n";
  if (!out_dir.empty()) {
    std::vector<std::string> paths = WriteEpisodeCsvs(out_dir, scenario, result);
    if (animation_data) {
      for (std::string& path : WriteAnimationFiles(out_dir, info, scenario, result)) {
        paths.push_back(std::move(path));
      }
    }
    for (const std::string& path : paths) {
      std::cout << "wrote:                 " << path << "\n";
    }
  }
  if (flags.Has("plots")) {
    std::cout << std::flush;
    RunPlotScript("plot_episode.py", {out_dir});
    for (const std::string& png :
         ExistingFiles({out_dir + "/trajectory.png", out_dir + "/metrics.png"})) {
      std::cout << "plot:                  " << png << "\n";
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
