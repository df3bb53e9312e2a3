// Side effects shared by the sigmaplan tools: output directories, the plot
// scripts (deploy/plots/*.py) and the evaluation progress bar.
#pragma once

#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>
#include <vector>

namespace sigmaplan::tools {

/// Creates `dir` (and its parents) if needed. Throws UsageError naming `flag`
/// if it cannot be created or is not a directory.
void EnsureOutputDir(const std::string& dir, const std::string& flag);

/// Folder of the plot scripts: $SIGMAPLAN_PLOTS_DIR if set and non-empty,
/// else SOURCE_DIR/deploy/plots of the build.
std::string PlotsDir();

/// PLOTS_DIR/script. Throws std::runtime_error if it is not a file (call it
/// before a long run so that a missing script fails at once).
std::string PlotScriptPath(const std::string& script);

/// Runs `/usr/bin/python3 PLOTS_DIR/script args...` (the script's own output
/// goes to stderr). Throws std::runtime_error if it cannot run or exits non-zero.
void RunPlotScript(const std::string& script, const std::vector<std::string>& args);

/// The files of `candidates` that exist (for printing what a plot script wrote).
std::vector<std::string> ExistingFiles(const std::vector<std::string>& candidates);

/// `[#####.....] 37/300 episodes, elapsed 1m12s, eta 2m05s`, redrawn in place
/// (carriage return) on `out`. Thread-safe.
class ProgressBar {
 public:
  ProgressBar(int total, std::ostream& out, int width = 30);
  /// Draws the empty bar.
  void Start();
  /// One more item done; redraws.
  void Tick();
  /// Final redraw and newline.
  void Finish();

  /// The bar text for `done` of `total` after `elapsed_s` (no '\r').
  static std::string Render(int done, int total, double elapsed_s, int width);

 private:
  void DrawLocked();

  int total_;
  int done_{0};
  int width_;
  std::ostream& out_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  bool finished_{false};
};

}  // namespace sigmaplan::tools
