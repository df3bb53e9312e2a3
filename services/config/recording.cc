#include "services/config/recording.h"

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>

#include "idl/config/recording.pb.h"

namespace sigmaplan {
namespace {

namespace pb = google::protobuf;
namespace cfg = sigmaplan::config;

void SetVec2(const Eigen::Vector2d& v, cfg::Vec2* out) {
  out->set_x(v.x());
  out->set_y(v.y());
}

Eigen::Vector2d GetVec2(const cfg::Vec2& v) { return {v.x(), v.y()}; }

cfg::RecordingHeader ToProto(const RecordingInfo& info) {
  cfg::RecordingHeader h;
  h.set_format_version(kRecordingFormatVersion);
  h.set_scenario_name(info.scenario_name);
  h.set_variant(info.variant);
  h.set_seed(info.seed);
  h.set_dt(info.dt);
  for (const Circle& c : info.obstacles) {
    cfg::Circle* pc = h.add_obstacles();
    SetVec2(c.center, pc->mutable_center());
    pc->set_radius(c.radius);
  }
  SetVec2(info.goal, h.mutable_goal());
  return h;
}

RecordingInfo FromProto(const cfg::RecordingHeader& h) {
  RecordingInfo info;
  info.scenario_name = h.scenario_name();
  info.variant = h.variant();
  info.seed = h.seed();
  info.dt = h.dt();
  for (const cfg::Circle& pc : h.obstacles()) {
    Circle c;
    c.center = GetVec2(pc.center());
    c.radius = pc.radius();
    info.obstacles.push_back(c);
  }
  info.goal = GetVec2(h.goal());
  return info;
}

cfg::StepRecord ToProto(const StepMetrics& m) {
  cfg::StepRecord r;
  r.set_step(m.step);
  r.set_time(m.time);
  cfg::Pose* robot = r.mutable_robot();
  robot->set_x(m.robot.x());
  robot->set_y(m.robot.y());
  robot->set_theta(m.robot.z());
  SetVec2(m.command, r.mutable_command());
  for (const Eigen::Vector2d& a : m.agents) {
    SetVec2(a, r.add_agents());
  }
  r.set_stage_cost(m.stage_cost);
  r.set_stage_qc(m.stage_qc);
  r.set_cumulative_cost(m.cumulative_cost);
  r.set_cumulative_qc(m.cumulative_qc);
  r.set_min_agent_distance(m.min_agent_distance);
  r.set_min_obstacle_distance(m.min_obstacle_distance);
  r.set_planner_ms(m.planner_ms);
  r.set_predicted_min_lcb(m.predicted_min_lcb);
  return r;
}

StepMetrics FromProto(const cfg::StepRecord& r) {
  StepMetrics m;
  m.step = r.step();
  m.time = r.time();
  m.robot = {r.robot().x(), r.robot().y(), r.robot().theta()};
  m.command = GetVec2(r.command());
  for (const cfg::Vec2& a : r.agents()) {
    m.agents.push_back(GetVec2(a));
  }
  m.stage_cost = r.stage_cost();
  m.stage_qc = r.stage_qc();
  m.cumulative_cost = r.cumulative_cost();
  m.cumulative_qc = r.cumulative_qc();
  m.min_agent_distance = r.min_agent_distance();
  m.min_obstacle_distance = r.min_obstacle_distance();
  m.planner_ms = r.planner_ms();
  m.predicted_min_lcb = r.predicted_min_lcb();
  return m;
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path)
    : path_(path), out_(path, std::ios::out | std::ios::binary | std::ios::trunc) {
  if (!out_) {
    throw RecordingError(path_ + ": cannot open recording for writing");
  }
}

RecordingWriter::~RecordingWriter() {
  try {
    if (out_.is_open()) {
      out_.close();
    }
  } catch (...) {
  }
}

void RecordingWriter::WriteHeader(const RecordingInfo& info) {
  if (header_written_) {
    throw RecordingError(path_ + ": recording header written twice");
  }
  if (!out_.is_open()) {
    throw RecordingError(path_ + ": recording is closed");
  }
  if (!pb::util::SerializeDelimitedToOstream(ToProto(info), &out_) || !out_.flush()) {
    throw RecordingError(path_ + ": cannot write recording header");
  }
  header_written_ = true;
}

void RecordingWriter::WriteHeader(const std::string& scenario_name, const std::string& variant,
                                  std::uint64_t seed, double dt,
                                  const std::vector<Circle>& obstacles,
                                  const Eigen::Vector2d& goal) {
  RecordingInfo info;
  info.scenario_name = scenario_name;
  info.variant = variant;
  info.seed = seed;
  info.dt = dt;
  info.obstacles = obstacles;
  info.goal = goal;
  WriteHeader(info);
}

void RecordingWriter::WriteStep(const StepMetrics& step) {
  if (!header_written_) {
    throw RecordingError(path_ + ": WriteStep before WriteHeader");
  }
  if (!out_.is_open()) {
    throw RecordingError(path_ + ": recording is closed");
  }
  if (!pb::util::SerializeDelimitedToOstream(ToProto(step), &out_) || !out_.flush()) {
    throw RecordingError(path_ + ": cannot write step " + std::to_string(step.step));
  }
}

void RecordingWriter::Close() {
  if (!out_.is_open()) {
    return;
  }
  out_.close();
  if (out_.fail()) {
    throw RecordingError(path_ + ": cannot close recording");
  }
}

Recording ReadRecording(const std::string& path) {
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    throw RecordingError(path + ": cannot open recording");
  }
  pb::io::IstreamInputStream stream(&in);

  Recording recording;
  cfg::RecordingHeader header;
  bool clean_eof = false;
  if (!pb::util::ParseDelimitedFromZeroCopyStream(&header, &stream, &clean_eof)) {
    throw RecordingError(
        path + (clean_eof ? ": empty recording (no header)" : ": corrupt recording header"));
  }
  if (header.format_version() != kRecordingFormatVersion) {
    throw RecordingError(path + ": unsupported recording format version " +
                         std::to_string(header.format_version()) + " (expected " +
                         std::to_string(kRecordingFormatVersion) + ")");
  }
  recording.header = FromProto(header);

  for (;;) {
    cfg::StepRecord record;
    clean_eof = false;
    if (!pb::util::ParseDelimitedFromZeroCopyStream(&record, &stream, &clean_eof)) {
      if (clean_eof) {
        break;
      }
      throw RecordingError(path + ": corrupt or truncated step record " +
                           std::to_string(recording.steps.size()));
    }
    recording.steps.push_back(FromProto(record));
  }
  if (in.bad()) {
    throw RecordingError(path + ": read error");
  }
  return recording;
}

}  // namespace sigmaplan
