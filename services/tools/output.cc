#include "services/tools/output.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include "services/tools/cli.h"
#include "services/tools/report.h"

#ifndef SIGMAPLAN_SOURCE_DIR
#error "SIGMAPLAN_SOURCE_DIR must be defined by the build"
#endif

namespace sigmaplan::tools {

void EnsureOutputDir(const std::string& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw UsageError(flag + ": cannot create directory '" + dir + "': " + ec.message());
  if (!fs::is_directory(dir, ec)) throw UsageError(flag + ": '" + dir + "' is not a directory");
}

std::string PlotsDir() {
  const char* env = std::getenv("SIGMAPLAN_PLOTS_DIR");
  if (env != nullptr && *env != '\0') return env;
  return std::string(SIGMAPLAN_SOURCE_DIR) + "/deploy/plots";
}

std::string PlotScriptPath(const std::string& script) {
  const std::string path = PlotsDir() + "/" + script;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("plot script not found: " + path +
                             " (set SIGMAPLAN_PLOTS_DIR to the folder of the plot scripts)");
  }
  return path;
}

void RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const std::string path = PlotScriptPath(script);
  std::string command = "/usr/bin/python3 " + ShellQuote(path);
  for (const std::string& a : args) command += " " + ShellQuote(a);
  command += " 1>&2";
  const int status = std::system(command.c_str());
  if (status == -1) throw std::runtime_error("cannot run " + command);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = WIFEXITED(status)
                                ? "exit status " + std::to_string(WEXITSTATUS(status))
                                : "killed by signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error(script + " failed (" + why + "): " + command);
  }
}

std::vector<std::string> ExistingFiles(const std::vector<std::string>& candidates) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const std::string& c : candidates) {
    if (std::filesystem::is_regular_file(c, ec)) out.push_back(c);
  }
  return out;
}

ProgressBar::ProgressBar(int total, std::ostream& out, int width)
    : total_(std::max(total, 0)),
      width_(std::max(width, 1)),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::Start() {
  std::lock_guard<std::mutex> lock(mutex_);
  start_ = std::chrono::steady_clock::now();
  DrawLocked();
}

void ProgressBar::Tick() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_ < total_) ++done_;
  DrawLocked();
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  DrawLocked();
  out_ << "\n" << std::flush;
  finished_ = true;
}

void ProgressBar::DrawLocked() {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  out_ << "\r" << Render(done_, total_, elapsed, width_) << std::flush;
}

std::string ProgressBar::Render(int done, int total, double elapsed_s, int width) {
  const int filled =
      total > 0 ? static_cast<int>(static_cast<long long>(done) * width / total) : width;
  std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] ";
  bar += std::to_string(done) + "/" + std::to_string(total) + " episodes, elapsed " +
         FormatDuration(elapsed_s) + ", eta ";
  if (done >= total) {
    bar += "0s";
  } else if (done == 0) {
    bar += "?";
  } else {
    bar += FormatDuration(elapsed_s / done * (total - done));
  }
  // Trailing spaces overwrite a longer previous line.
  return bar + "   ";
}

}  // namespace sigmaplan::tools
