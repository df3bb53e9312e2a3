#include "services/tools/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace sigmaplan::tools {
namespace {

/// "0 / 0.25 / 0.5" from kViolationThresholds.
std::string ThresholdList() {
  std::string out;
  for (std::size_t i = 0; i < kViolationThresholds.size(); ++i) {
    if (i > 0) out += " / ";
    std::ostringstream os;
    os << kViolationThresholds[i];
    out += os.str();
  }
  return out;
}

template <typename T, std::size_t N>
std::string SlashList(const std::array<T, N>& values) {
  std::ostringstream os;
  for (std::size_t i = 0; i < N; ++i) os << (i > 0 ? " / " : "") << values[i];
  return os.str();
}

std::string Threshold(double t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

}  // namespace

void WriteTextFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << content;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

Band MeanBand(const std::vector<double>& values) {
  Band b;
  double sum = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++b.n;
    }
  }
  if (b.n == 0) return b;
  b.mean = sum / b.n;
  double sq = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) sq += (v - b.mean) * (v - b.mean);
  }
  b.half_width = 1.96 * std::sqrt(sq / b.n);
  return b;
}

std::array<int, 3> CountStepsBelow(const std::vector<double>& per_step_values) {
  std::array<int, 3> out{};
  for (double v : per_step_values) {
    for (std::size_t i = 0; i < kViolationThresholds.size(); ++i) {
      if (v < kViolationThresholds[i]) ++out[i];
    }
  }
  return out;
}

VariantStats Aggregate(const std::string& variant, const std::vector<EpisodeSummary>& episodes) {
  VariantStats s;
  s.variant = variant;
  s.episodes = static_cast<int>(episodes.size());
  std::vector<double> min_agent;
  std::vector<double> min_obstacle;
  std::vector<double> cost;
  std::vector<double> qc;
  std::vector<double> mean_ms;
  double time_to_goal = 0.0;
  for (const EpisodeSummary& e : episodes) {
    for (std::size_t i = 0; i < kViolationThresholds.size(); ++i) {
      if (e.agent_steps_below[i] > 0) ++s.agent_episodes_below[i];
      s.agent_steps_below[i] += e.agent_steps_below[i];
    }
    if (e.obstacle_steps_below[0] > 0) ++s.obstacle_episodes_below;
    s.obstacle_steps_below += e.obstacle_steps_below[0];
    if (e.contact_steps > 0) ++s.contact_episodes;
    s.contact_steps += e.contact_steps;
    if (e.contact_steps_before_goal > 0) ++s.contact_episodes_before_goal;
    s.contact_steps_before_goal += e.contact_steps_before_goal;
    min_agent.push_back(e.min_agent_distance);
    min_obstacle.push_back(e.min_obstacle_distance);
    cost.push_back(e.cumulative_cost);
    qc.push_back(e.cumulative_qc);
    mean_ms.push_back(e.mean_planner_ms);
    if (e.goal_reached) {
      ++s.goal_reached;
      time_to_goal += e.time_to_goal;
    }
    s.max_planner_ms = std::isnan(s.max_planner_ms) ? e.max_planner_ms
                                                    : std::max(s.max_planner_ms, e.max_planner_ms);
  }
  s.min_agent_distance = MeanBand(min_agent);
  s.min_obstacle_distance = MeanBand(min_obstacle);
  s.cumulative_cost = MeanBand(cost);
  s.cumulative_qc = MeanBand(qc);
  s.mean_planner_ms = MeanBand(mean_ms).mean;
  if (s.goal_reached > 0) s.mean_time_to_goal = time_to_goal / s.goal_reached;
  return s;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long long total = std::llround(seconds);
  const long long h = total / 3600;
  const long long m = (total / 60) % 60;
  const long long sec = total % 60;
  char buf[64];
  if (h > 0) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm%02llds", h, m, sec);
  } else if (m > 0) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", m, sec);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", sec);
  }
  return buf;
}

std::string FormatFixed(double value, int precision) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, value);
  return buf;
}

std::string FormatBand(const Band& band, int precision) {
  if (band.n == 0) return "n/a";
  return FormatFixed(band.mean, precision) + " ± " + FormatFixed(band.half_width, precision);
}

std::string FormatEpisodeSummary(const EpisodeInfo& info, const EpisodeResult& result) {
  const EpisodeSummary& s = result.summary;
  const int steps = static_cast<int>(result.steps.size());
  std::ostringstream os;
  os << "scenario:              " << info.scenario_name << " (" << info.scenario_path << ")\n";
  if (!info.instance.empty()) os << "instance:              " << info.instance << "\n";
  os << "variant:               " << info.variant << "\n";
  os << "seed:                  " << info.seed << "\n";
  os << "steps:                 " << steps << " (" << FormatFixed(steps * info.dt, 2) << " s at dt "
     << info.dt << " s)\n";
  os << "goal reached:          ";
  if (s.goal_reached) {
    os << "yes, time to goal " << FormatFixed(s.time_to_goal, 2) << " s\n";
  } else {
    os << "no\n";
  }
  if (!result.steps.empty()) {
    const Eigen::Vector2d end = result.steps.back().robot.head<2>();
    os << "final position:        (" << FormatFixed(end.x(), 3) << ", " << FormatFixed(end.y(), 3)
       << "), " << FormatFixed((end - result.goal).norm(), 3) << " m from the goal\n";
  }
  os << "min distance to people:    " << FormatFixed(s.min_agent_distance, 3)
     << " m (centre to centre)\n";
  os << "min distance to obstacles: " << FormatFixed(s.min_obstacle_distance, 3)
     << " m (to the boundary)\n";
  os << "agent violations:      " << SlashList(s.agent_steps_below) << " steps below "
     << ThresholdList() << " m\n";
  os << "obstacle violations:   " << s.obstacle_steps_below[0] << " steps below "
     << Threshold(kViolationThresholds[0]) << " m\n";
  os << "contacts:              " << s.contact_steps << " steps, " << s.contact_steps_before_goal
     << " before the goal (bodies overlap: each person's own radius), min clearance "
     << FormatFixed(s.min_agent_clearance, 3) << " m\n";
  os << "cumulative cost:       " << FormatFixed(s.cumulative_cost, 3) << "\n";
  os << "cumulative Q_c:        " << FormatFixed(s.cumulative_qc, 3) << "\n";
  os << "planner ms/iteration:  mean " << FormatFixed(s.mean_planner_ms, 2) << ", max "
     << FormatFixed(s.max_planner_ms, 2) << "\n";
  return os.str();
}

std::string FormatEvalSummary(const EvalInfo& info, const std::vector<VariantStats>& variants) {
  const std::string thresholds = ThresholdList();
  const std::string obstacle_threshold = Threshold(kViolationThresholds[0]);
  std::ostringstream os;
  os << "# sigmaplan-eval: " << info.scenario_name << "\n\n";
  os << "- scenario: `" << info.scenario_path << "`\n";
  os << "- episodes per variant: " << info.episodes << ", seeds " << info.seed_base << " to "
     << info.seed_base + static_cast<std::uint64_t>(std::max(info.episodes, 1) - 1)
     << " (the same seeds for every variant: paired comparison)\n";
  if (!info.family.empty()) {
    os << "- instances: the scenario is the family " << info.family
       << "; episode e runs its instance drawn with the episode's seed, the same instance for "
          "every variant\n";
  }
  os << "- violations: steps whose distance to the nearest person (centre to centre) is below "
     << thresholds << " m, or to an obstacle boundary below " << obstacle_threshold
     << " m; \"episodes\" counts episodes with at least one such step, \"steps\" sums them\n";
  os << "- contacts: steps where the robot's body overlaps a person's (centre distance below "
        "cost.robot_radius + the person's radius), episodes / steps as for violations; in "
        "brackets those before the goal was reached (after it, the robot stands at its goal)\n";
  os << "- bands: mean ± 1.96·std over episodes (population std); distances are each "
        "episode's minimum, costs each episode's final cumulative value\n\n";

  os << "| variant | episodes | agent viol. episodes (<" << thresholds
     << " m) | agent viol. steps (<" << thresholds << " m) | obstacle viol. episodes / steps (<"
     << obstacle_threshold
     << " m) | contact episodes / steps (before the goal) | min agent dist [m] | "
        "min obstacle dist [m] | final cum. cost | final cum. Q_c "
        "| goal reached | mean time to goal [s] | planner ms/iter mean | planner ms/iter max |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const VariantStats& v : variants) {
    os << "| " << v.variant << " | " << v.episodes << " | " << SlashList(v.agent_episodes_below)
       << " | " << SlashList(v.agent_steps_below) << " | " << v.obstacle_episodes_below << " / "
       << v.obstacle_steps_below << " | " << v.contact_episodes << " / " << v.contact_steps << " ("
       << v.contact_episodes_before_goal << " / " << v.contact_steps_before_goal << ") | "
       << FormatBand(v.min_agent_distance, 3) << " | " << FormatBand(v.min_obstacle_distance, 3)
       << " | " << FormatBand(v.cumulative_cost, 2) << " | " << FormatBand(v.cumulative_qc, 2)
       << " | " << v.goal_reached << "/" << v.episodes << " | "
       << FormatFixed(v.mean_time_to_goal, 2) << " | " << FormatFixed(v.mean_planner_ms, 2) << " | "
       << FormatFixed(v.max_planner_ms, 2) << " |\n";
  }
  os << "\nTotal wall time: " << FormatFixed(info.wall_seconds, 1) << " s ("
     << FormatDuration(info.wall_seconds) << ") on " << info.jobs << " worker thread"
     << (info.jobs == 1 ? "" : "s") << "\n\n";
  os << "Command: `" << info.command_line << "`\n";
  return os.str();
}

std::string CsvNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

void WriteStepsCsv(std::ostream& out, const std::vector<StepMetrics>& steps) {
  out << kStepsCsvHeader << "\n";
  for (const StepMetrics& m : steps) {
    out << m.step << ',' << CsvNumber(m.time) << ',' << CsvNumber(m.robot.x()) << ','
        << CsvNumber(m.robot.y()) << ',' << CsvNumber(m.robot.z()) << ','
        << CsvNumber(m.command.x()) << ',' << CsvNumber(m.command.y()) << ','
        << CsvNumber(m.stage_cost) << ',' << CsvNumber(m.cumulative_cost) << ','
        << CsvNumber(m.cumulative_qc) << ',' << CsvNumber(m.min_agent_distance) << ','
        << CsvNumber(m.min_obstacle_distance) << ',' << CsvNumber(m.planner_ms) << ','
        << CsvNumber(m.min_agent_clearance) << "\n";
  }
}

void WriteAgentsCsv(std::ostream& out, const std::vector<StepMetrics>& steps) {
  out << kAgentsCsvHeader << "\n";
  for (const StepMetrics& m : steps) {
    for (std::size_t a = 0; a < m.agents.size(); ++a) {
      // Without ids (a hand-made step) the people are numbered in order.
      const std::size_t id = a < m.agent_ids.size() ? m.agent_ids[a] : a;
      out << m.step << ',' << id << ',' << CsvNumber(m.agents[a].x()) << ','
          << CsvNumber(m.agents[a].y()) << "\n";
    }
  }
}

void WriteWorldCsv(std::ostream& out, const Scenario& scenario, const EpisodeResult& result) {
  out << kWorldCsvHeader << "\n";
  for (const Circle& c : result.obstacles) {
    out << "obstacle," << CsvNumber(c.center.x()) << ',' << CsvNumber(c.center.y()) << ','
        << CsvNumber(c.radius) << "\n";
  }
  out << "goal," << CsvNumber(result.goal.x()) << ',' << CsvNumber(result.goal.y()) << ','
      << CsvNumber(scenario.goal_checker.xy_tolerance) << "\n";
  out << "start," << CsvNumber(scenario.robot_start.x()) << ','
      << CsvNumber(scenario.robot_start.y()) << ",0\n";
  for (const Eigen::Vector2d& p : result.path) {  // the followed grid path, in order
    out << "path," << CsvNumber(p.x()) << ',' << CsvNumber(p.y()) << ",0\n";
  }
}

std::vector<std::string> WriteEpisodeCsvs(const std::string& dir, const Scenario& scenario,
                                          const EpisodeResult& result) {
  std::vector<std::string> paths;
  std::ostringstream steps;
  std::ostringstream agents;
  std::ostringstream world;
  WriteStepsCsv(steps, result.steps);
  WriteAgentsCsv(agents, result.steps);
  WriteWorldCsv(world, scenario, result);
  std::vector<std::pair<const char*, std::string>> files = {
      {"steps.csv", steps.str()}, {"agents.csv", agents.str()}, {"world.csv", world.str()}};
  if (!scenario.walls.empty()) {
    std::ostringstream walls;
    WriteWallsCsv(walls, scenario.walls);
    files.emplace_back("walls.csv", walls.str());
  }
  if (!scenario.map_file.empty()) files.emplace_back("map.txt", MapFileLine(scenario));
  for (const auto& [name, text] : files) {
    paths.push_back(dir + "/" + name);
    WriteTextFile(paths.back(), text);
  }
  return paths;
}

void WritePeopleCsv(std::ostream& out, const std::vector<StepForecast>& forecasts) {
  out << kPeopleCsvHeader << "\n";
  for (std::size_t step = 0; step < forecasts.size(); ++step) {
    const StepForecast& f = forecasts[step];
    for (std::size_t a = 0; a < f.truth.size(); ++a) {
      out << step << ',' << f.truth_ids[a] << ',' << CsvNumber(f.truth[a].x()) << ','
          << CsvNumber(f.truth[a].y()) << "\n";
    }
  }
}

void WriteForecastsCsv(std::ostream& out, const std::vector<StepForecast>& forecasts) {
  out << kForecastsCsvHeader << "\n";
  for (std::size_t step = 0; step < forecasts.size(); ++step) {
    const StepForecast& f = forecasts[step];
    const int horizon = static_cast<int>(f.moments.size()) - 1;
    for (int k = 0; k <= horizon; ++k) {
      if (k % kForecastStride != 0 && k != horizon) continue;
      for (std::size_t i = 0; i < f.predicted_ids.size(); ++i) {
        const AgentMoments& m = f.moments[k][i];
        out << step << ',' << f.predicted_ids[i] << ',' << k << ',' << CsvNumber(m.mean.x()) << ','
            << CsvNumber(m.mean.y()) << ',' << CsvNumber(m.cov(0, 0)) << ','
            << CsvNumber(m.cov(0, 1)) << ',' << CsvNumber(m.cov(1, 1)) << "\n";
      }
    }
  }
}

void WriteSamplesCsv(std::ostream& out, const std::vector<StepForecast>& forecasts) {
  out << kSamplesCsvHeader << "\n";
  const auto rows = [&out](std::size_t step, int sample, double cost, double weight,
                           const Eigen::Matrix2Xd& positions) {
    for (int k = 0; k < positions.cols(); ++k) {
      out << step << ',' << sample << ',' << CsvNumber(cost) << ',' << CsvNumber(weight) << ',' << k
          << ',' << CsvNumber(positions(0, k)) << ',' << CsvNumber(positions(1, k)) << "\n";
    }
  };
  for (std::size_t step = 0; step < forecasts.size(); ++step) {
    const StepForecast& f = forecasts[step];
    rows(step, -1, f.plan_cost, std::numeric_limits<double>::quiet_NaN(), f.plan);
    for (std::size_t i = 0; i < f.samples.size(); ++i) {
      rows(step, f.sample_index[i], f.sample_cost[i], f.sample_weight[i], f.samples[i]);
    }
  }
}

void WriteWallsCsv(std::ostream& out, const std::vector<Wall>& walls) {
  out << kWallsCsvHeader << "\n";
  for (std::size_t w = 0; w < walls.size(); ++w) {
    for (const Eigen::Vector2d& p : walls[w].points) {
      out << w << ',' << (walls[w].closed ? 1 : 0) << ',' << CsvNumber(walls[w].thickness) << ','
          << CsvNumber(p.x()) << ',' << CsvNumber(p.y()) << "\n";
    }
  }
}

std::string MapFileLine(const Scenario& scenario) {
  if (scenario.map_file.empty()) return "";
  return "map: " + std::filesystem::absolute(scenario.map_file).lexically_normal().string() + "\n";
}

std::string FormatEpisodeHeader(const EpisodeInfo& info, const Scenario& scenario,
                                const EpisodeResult& result) {
  std::ostringstream os;
  os << "scenario: " << info.scenario_name << "\n";
  os << "scenario_file: " << info.scenario_path << "\n";
  os << "variant: " << info.variant << "\n";
  os << "seed: " << info.seed << "\n";
  os << "dt: " << CsvNumber(info.dt) << "\n";
  os << "steps: " << result.steps.size() << "\n";
  os << "horizon: " << scenario.planner.mppi.horizon << "\n";
  os << "samples: " << scenario.planner.mppi.samples << "\n";
  os << "robot_radius: " << CsvNumber(scenario.planner.cost.robot_radius) << "\n";
  os << "agent_radius: " << CsvNumber(scenario.planner.cost.agent_radius) << "\n";
  os << MapFileLine(scenario);
  return os.str();
}

std::vector<std::string> WriteAnimationFiles(const std::string& dir, const EpisodeInfo& info,
                                             const Scenario& scenario,
                                             const EpisodeResult& result) {
  std::vector<std::string> paths;
  std::ostringstream people;
  std::ostringstream forecasts;
  std::ostringstream samples;
  WritePeopleCsv(people, result.forecasts);
  WriteForecastsCsv(forecasts, result.forecasts);
  WriteSamplesCsv(samples, result.forecasts);
  for (const auto& [name, text] : {std::pair<const char*, std::string>{
                                       "episode.txt", FormatEpisodeHeader(info, scenario, result)},
                                   {"people.csv", people.str()},
                                   {"forecasts.csv", forecasts.str()},
                                   {"samples.csv", samples.str()}}) {
    paths.push_back(dir + "/" + name);
    WriteTextFile(paths.back(), text);
  }
  return paths;
}

void WriteEvalCsvRows(std::ostream& out, const std::string& variant, int episode,
                      std::uint64_t seed, const std::vector<StepMetrics>& steps) {
  for (const StepMetrics& m : steps) {
    out << variant << ',' << episode << ',' << seed << ',' << m.step << ',' << CsvNumber(m.time)
        << ',' << CsvNumber(m.cumulative_cost) << ',' << CsvNumber(m.cumulative_qc) << ','
        << CsvNumber(m.min_agent_distance) << ',' << CsvNumber(m.min_obstacle_distance) << ','
        << CsvNumber(m.planner_ms) << ',' << CsvNumber(m.robot.x()) << ',' << CsvNumber(m.robot.y())
        << ',' << CsvNumber(m.min_agent_clearance) << "\n";
  }
}

}  // namespace sigmaplan::tools
