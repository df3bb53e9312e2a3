// Episode recordings: a file of length-delimited protobuf messages
// (idl/config/recording.proto): one RecordingHeader, then one StepRecord per
// step. Written step by step (each step is flushed, so a run that dies still
// leaves a readable prefix) and read back whole.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "predictor/agent_model.h"
#include "simulator/episode.h"

namespace sigmaplan {

/// A recording could not be written or read (I/O error, corrupt or truncated
/// file, wrong format version, header missing or written twice).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a recording says about its episode before the first step.
struct RecordingInfo {
  std::string scenario_name;
  std::string variant;  ///< prediction variant name, e.g. "ecut-aware", "mc-20"
  std::uint64_t seed{0};
  double dt{0.0};  ///< [s]
  std::vector<Circle> obstacles;
  Eigen::Vector2d goal{Eigen::Vector2d::Zero()};  ///< [m]
};

struct Recording {
  RecordingInfo header;
  std::vector<StepMetrics> steps;
};

/// Version written into every header; ReadRecording rejects other versions.
constexpr std::uint32_t kRecordingFormatVersion = 1;

class RecordingWriter {
 public:
  /// Creates (truncates) `path`. Throws RecordingError if it cannot be opened.
  explicit RecordingWriter(const std::string& path);
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  ~RecordingWriter();

  /// Must be called exactly once, before any WriteStep.
  void WriteHeader(const RecordingInfo& info);
  void WriteHeader(const std::string& scenario_name, const std::string& variant, std::uint64_t seed,
                   double dt, const std::vector<Circle>& obstacles, const Eigen::Vector2d& goal);

  /// Appends one step and flushes it. Throws RecordingError on I/O failure or
  /// if no header was written.
  void WriteStep(const StepMetrics& step);

  /// Flushes and closes the file (also done by the destructor, which does not
  /// throw). Throws RecordingError if the final flush fails.
  void Close();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  bool header_written_{false};
};

/// Reads a whole recording. Throws RecordingError.
Recording ReadRecording(const std::string& path);

}  // namespace sigmaplan
