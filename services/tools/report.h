// Reports of the sigmaplan tools: summary statistics over episodes, the text
// and markdown summaries, and the CSV files read by deploy/plots/*.py.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "simulator/episode.h"
#include "simulator/scenario.h"

namespace sigmaplan::tools {

/// Mean and 95% band half-width 1.96 * std (population std, as
/// deploy/plots/plot_eval.py) of the finite values; `n` counts them. With
/// n == 0 both are NaN; with n == 1 the half-width is 0.
struct Band {
  double mean{std::numeric_limits<double>::quiet_NaN()};
  double half_width{std::numeric_limits<double>::quiet_NaN()};
  int n{0};
};
Band MeanBand(const std::vector<double>& values);

/// Steps of `steps` whose value is below each of kViolationThresholds
/// (strictly). Counts the same way as EpisodeSummary's *_steps_below.
std::array<int, 3> CountStepsBelow(const std::vector<double>& per_step_values);

/// One variant of an evaluation, aggregated over its episodes.
struct VariantStats {
  std::string variant;
  int episodes{0};
  /// Episodes with at least one step whose agent distance is below
  /// kViolationThresholds[i], and the number of such steps summed over episodes.
  std::array<int, 3> agent_episodes_below{};
  std::array<int, 3> agent_steps_below{};
  /// The same for the obstacle distance below kViolationThresholds[0] (0 m).
  int obstacle_episodes_below{0};
  int obstacle_steps_below{0};
  /// Episodes with a contact (EpisodeSummary::contact_steps > 0), and the
  /// contact steps summed over episodes.
  int contact_episodes{0};
  int contact_steps{0};
  /// The same for the contacts before the goal (contact_steps_before_goal).
  int contact_episodes_before_goal{0};
  int contact_steps_before_goal{0};
  Band min_agent_distance;     ///< over episodes of the per-episode minimum
  Band min_obstacle_distance;  ///< over episodes of the per-episode minimum
  Band cumulative_cost;        ///< final cumulative cost
  Band cumulative_qc;          ///< final cumulative Q_c
  int goal_reached{0};
  double mean_time_to_goal{std::numeric_limits<double>::quiet_NaN()};  ///< of those that reached
  double mean_planner_ms{std::numeric_limits<double>::quiet_NaN()};    ///< mean of episode means
  double max_planner_ms{std::numeric_limits<double>::quiet_NaN()};     ///< max of episode maxima
};
VariantStats Aggregate(const std::string& variant, const std::vector<EpisodeSummary>& episodes);

/// "12s", "1m12s", "2h03m04s" (rounded to whole seconds; negative/NaN: "?").
std::string FormatDuration(double seconds);
/// "0.412 ± 0.203" with `precision` decimals; "n/a" when n == 0.
std::string FormatBand(const Band& band, int precision);
/// Fixed `precision` decimals; "n/a" for NaN, "inf"/"-inf" for infinities.
std::string FormatFixed(double value, int precision);

/// What the sim summary says about where the episode came from.
struct EpisodeInfo {
  std::string scenario_name;
  std::string scenario_path;
  std::string variant;
  std::uint64_t seed{0};
  double dt{0.0};
  /// A scenario family's instance ("family NAME, seed S"); empty: an ordinary scenario.
  std::string instance;
};
/// Human-readable summary of one episode (several lines, ends with '\n').
std::string FormatEpisodeSummary(const EpisodeInfo& info, const EpisodeResult& result);

/// What the evaluation summary says about the run.
struct EvalInfo {
  std::string scenario_name;
  std::string scenario_path;
  int episodes{0};
  std::uint64_t seed_base{0};
  int jobs{1};
  double wall_seconds{0.0};
  std::string command_line;
  /// The scenario family's name when the scenario is one (episode e runs its
  /// instance seed-base + e); empty: an ordinary scenario.
  std::string family;
};
/// summary.md: a title, the settings, one markdown table row per variant,
/// the total wall time and the command line.
std::string FormatEvalSummary(const EvalInfo& info, const std::vector<VariantStats>& variants);

// CSV files (headers as deploy/plots/plot_episode.py and plot_eval.py expect).
inline constexpr char kStepsCsvHeader[] =
    "step,t,robot_x,robot_y,robot_theta,cmd_x,cmd_y,stage_cost,cum_cost,cum_qc,"
    "min_agent_dist,min_obstacle_dist,planner_ms,min_agent_clearance";
inline constexpr char kAgentsCsvHeader[] = "step,agent,x,y";
inline constexpr char kWorldCsvHeader[] = "kind,x,y,r";
inline constexpr char kEvalCsvHeader[] =
    "variant,episode,seed,step,t,cum_cost,cum_qc,min_agent_dist,min_obstacle_dist,planner_ms,"
    "robot_x,robot_y,min_agent_clearance";

/// Writes `content` to `path` (truncating). Throws std::runtime_error on failure.
void WriteTextFile(const std::string& path, const std::string& content);

/// A number as CSV text: up to 10 significant digits, "inf"/"nan" as Python reads them.
std::string CsvNumber(double value);

/// steps.csv: one row per step (state after the step).
void WriteStepsCsv(std::ostream& out, const std::vector<StepMetrics>& steps);
/// agents.csv: one row per step and agent, the true positions after the step.
void WriteAgentsCsv(std::ostream& out, const std::vector<StepMetrics>& steps);
/// world.csv: the obstacles, the goal (r = goal tolerance), the robot start (r = 0).
void WriteWorldCsv(std::ostream& out, const Scenario& scenario, const EpisodeResult& result);

/// Writes DIR/steps.csv, DIR/agents.csv, DIR/world.csv and, if the scenario
/// has them, DIR/walls.csv (WriteWallsCsv) and DIR/map.txt (its MapFileLine),
/// which deploy/plots/plot_episode.py draws; returns their paths.
/// Throws std::runtime_error on an I/O error.
std::vector<std::string> WriteEpisodeCsvs(const std::string& dir, const Scenario& scenario,
                                          const EpisodeResult& result);

// The animation files of sigmaplan-episode --animation-data (headers as
// deploy/plots/animate_episode.py expects); their rows need
// EpisodeResult::forecasts (EpisodeOptions::record_forecasts).
inline constexpr char kPeopleCsvHeader[] = "step,agent,x,y";
inline constexpr char kForecastsCsvHeader[] = "step,agent,k,x,y,cxx,cxy,cyy";
inline constexpr char kSamplesCsvHeader[] = "step,sample,cost,weight,k,x,y";
inline constexpr char kWallsCsvHeader[] = "wall,closed,thickness,x,y";
/// forecasts.csv has the horizon steps 0, kForecastStride, 2 kForecastStride, ... and H.
inline constexpr int kForecastStride = 10;

/// people.csv: per step, the true positions of the people present when the
/// planner planned it (before the step; agents.csv has them after it).
void WritePeopleCsv(std::ostream& out, const std::vector<StepForecast>& forecasts);
/// forecasts.csv: per step and predicted person (by tracker id, which is the
/// scenario index), the planner's mean and covariance along its plan at the
/// horizon steps of kForecastStride (k = 0: its belief).
void WriteForecastsCsv(std::ostream& out, const std::vector<StepForecast>& forecasts);
/// samples.csv: per step, the robot positions at k = 0..H of the plan
/// (sample -1, the cost of its trace, weight nan) and of the recorded samples
/// (their index, cost S_m and weight).
void WriteSamplesCsv(std::ostream& out, const std::vector<StepForecast>& forecasts);
/// walls.csv: one row per point of each wall (numbered from 0), in order.
void WriteWallsCsv(std::ostream& out, const std::vector<Wall>& walls);
/// "map: FILE\n", FILE the scenario's map_server YAML file as an absolute
/// path; "" if the scenario has no map.
std::string MapFileLine(const Scenario& scenario);
/// episode.txt: "key: value" lines: scenario, scenario_file, variant, seed,
/// dt, steps, horizon, samples, robot_radius, agent_radius and, if the
/// scenario has one, map (the map_server YAML file, an absolute path).
std::string FormatEpisodeHeader(const EpisodeInfo& info, const Scenario& scenario,
                                const EpisodeResult& result);

/// Writes DIR/episode.txt, people.csv, forecasts.csv and samples.csv (the
/// walls and the map come with WriteEpisodeCsvs); returns their paths.
/// Throws std::runtime_error on an I/O error.
std::vector<std::string> WriteAnimationFiles(const std::string& dir, const EpisodeInfo& info,
                                             const Scenario& scenario, const EpisodeResult& result);

/// Rows of the evaluation CSV for one episode (no header).
void WriteEvalCsvRows(std::ostream& out, const std::string& variant, int episode,
                      std::uint64_t seed, const std::vector<StepMetrics>& steps);

}  // namespace sigmaplan::tools
