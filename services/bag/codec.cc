#include "services/bag/codec.h"

#include <charconv>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include "services/transport/fastdds/fastdds_participant.h"

namespace sigmaplan::bag {
namespace {

using msgs::MessageType;

/// Short numbers for the text form.
std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string Vec(std::initializer_list<double> values) {
  std::string out = "(";
  bool first = true;
  for (const double v : values) {
    out += (first ? "" : ", ") + Num(v);
    first = false;
  }
  return out + ")";
}

std::string Quoted(const std::string& text) {
  constexpr std::size_t kMax = 60;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7F ? '?' : text[i];
  }
  if (text.size() > kMax) out += "...";
  return out + "'";
}

std::string HeaderText(const msgs::Header& h) {
  return "[" + Quoted(h.frame_id) + " " + FormatTime(h.stamp_ns) + "]";
}

std::string Pose(const msgs::Pose2& p) { return Vec({p.x, p.y, p.yaw}); }

std::string StateName(std::uint8_t state) {
  switch (state) {
    case msgs::PlannerStatus::kPlanning:
      return "PLANNING";
    case msgs::PlannerStatus::kWaiting:
      return "WAITING";
    case msgs::PlannerStatus::kStopped:
      return "STOPPED";
    case msgs::PlannerStatus::kGoalReached:
      return "GOAL_REACHED";
    default:
      return std::to_string(state);
  }
}

/// At most this many items of a list in the text form.
constexpr std::size_t kListed = 4;

template <class Items, class Fn>
std::string List(const Items& items, Fn&& fn) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < kListed; ++i) {
    out += (i == 0 ? ": " : ", ") + fn(items[i]);
  }
  if (items.size() > kListed) out += ", ...";
  return out;
}

std::string Text(const msgs::Twist& m) {
  return "linear " + Vec({m.linear.x(), m.linear.y(), m.linear.z()}) + " angular " +
         Vec({m.angular.x(), m.angular.y(), m.angular.z()});
}
std::string Text(const msgs::PoseStamped& m) {
  return HeaderText(m.header) + " pose " + Pose(m.pose);
}
std::string Text(const msgs::Odometry& m) {
  return HeaderText(m.header) + " child " + Quoted(m.child_frame_id) + " pose " + Pose(m.pose) +
         " twist " + Text(m.twist);
}
std::string Text(const msgs::Path& m) {
  std::string out = HeaderText(m.header) + " " + std::to_string(m.poses.size()) + " poses";
  if (!m.poses.empty()) {
    out += ", first " + Pose(m.poses.front().pose) + " last " + Pose(m.poses.back().pose);
  }
  return out;
}
std::string Text(const msgs::OccupancyGrid& m) {
  return HeaderText(m.header) + " " + std::to_string(m.width) + " x " + std::to_string(m.height) +
         " cells of " + FormatDouble(m.resolution) + " m, origin " + Pose(m.origin);
}
std::string Text(const msgs::Clock& m) { return "clock " + FormatTime(m.clock_ns); }
std::string Text(const msgs::MarkerArray& m) {
  return std::to_string(m.markers.size()) + " markers" + List(m.markers, [](const msgs::Marker& k) {
           return Quoted(k.ns) + "/" + std::to_string(k.id) + " type " + std::to_string(k.type);
         });
}
std::string Text(const msgs::AgentDetections& m) {
  return HeaderText(m.header) + " " + std::to_string(m.detections.size()) + " detections" +
         List(m.detections, [](const msgs::AgentDetection& d) {
           return std::to_string(d.id) + " at " + Vec({d.position.x(), d.position.y()});
         });
}
std::string Text(const msgs::AgentBeliefs& m) {
  return HeaderText(m.header) + " detections " + FormatTime(m.detection_stamp_ns) + " " +
         std::to_string(m.agents.size()) + " agents" +
         List(m.agents, [](const msgs::AgentBeliefMsg& a) {
           return std::to_string(a.id) + " at " + Vec({a.position.x(), a.position.y()}) + " v " +
                  Vec({a.velocity.x(), a.velocity.y()});
         });
}
std::string Text(const msgs::RolloutRequest& m) {
  return HeaderText(m.header) + " iteration " + std::to_string(m.iteration) + " samples " +
         std::to_string(m.samples) + " horizon " + std::to_string(m.nominal.cols()) + " agents " +
         std::to_string(m.agents.size()) + " shards " + std::to_string(m.shards.size());
}
std::string Text(const msgs::RolloutCosts& m) {
  return HeaderText(m.header) + " iteration " + std::to_string(m.iteration) + " worker " +
         Quoted(m.worker_id) + " samples [" + std::to_string(m.begin) + ", " +
         std::to_string(m.end) + ") " + std::to_string(m.costs.size()) + " costs";
}
std::string Text(const msgs::AgentForecast& m) {
  return HeaderText(m.header) + " iteration " + std::to_string(m.iteration) + " dt " + Num(m.dt) +
         " " + std::to_string(m.agents.size()) + " agents" +
         List(m.agents, [](const msgs::AgentPrediction& a) {
           return std::to_string(a.id) + " " + std::to_string(a.steps.size()) + " steps";
         });
}
std::string Text(const msgs::PlanMsg& m) {
  std::string out = HeaderText(m.header) + " iteration " + std::to_string(m.iteration) + " robot " +
                    Vec({m.robot_state.x(), m.robot_state.y(), m.robot_state.z()}) + " horizon " +
                    std::to_string(m.controls.cols());
  if (m.controls.cols() > 0 && m.controls.rows() >= 2) {
    out += " first control " + Vec({m.controls(0, 0), m.controls(1, 0)});
  }
  return out + " min cost " + Num(m.min_cost);
}
std::string Text(const msgs::PlannerStatus& m) {
  return HeaderText(m.header) + " iteration " + std::to_string(m.iteration) + " " +
         StateName(m.state) + (m.reason.empty() ? "" : " " + Quoted(m.reason)) + " samples " +
         std::to_string(m.samples) + " (" + std::to_string(m.samples_local) + " local, " +
         std::to_string(m.samples_remote) + " remote) " + Num(m.iteration_ns * 1e-6) + " ms " +
         std::to_string(m.workers.size()) + " workers";
}
std::string Text(const msgs::WorkerStatus& m) {
  return HeaderText(m.header) + " worker " + Quoted(m.worker_id) + " threads " +
         std::to_string(m.threads) + " shards " + std::to_string(m.shards_evaluated) + " samples " +
         std::to_string(m.samples_evaluated);
}
std::string Text(const msgs::EstimatorStatus& m) {
  return HeaderText(m.header) + " tracks " + std::to_string(m.tracks) + " detections accepted " +
         std::to_string(m.detections_accepted);
}
std::string Text(const msgs::AgentStates& m) {
  return HeaderText(m.header) + " " + std::to_string(m.agents.size()) + " agents" +
         List(m.agents, [](const msgs::AgentState& a) {
           return std::to_string(a.id) + " at " + Vec({a.position.x(), a.position.y()});
         });
}
std::string Text(const msgs::ParticipantEntitiesInfo& m) {
  return std::to_string(m.nodes.size()) + " nodes" +
         List(m.nodes, [](const msgs::NodeEntitiesInfo& n) {
           return Quoted(n.node_namespace + (n.node_namespace == "/" ? "" : "/") + n.node_name);
         });
}
std::string Text(const msgs::TfMessage& m) {
  return std::to_string(m.transforms.size()) + " transforms" +
         List(m.transforms, [](const msgs::TransformStamped& t) {
           return Quoted(t.header.frame_id) + " -> " + Quoted(t.child_frame_id) + " " +
                  Pose(t.transform);
         });
}

// ---- CSV ----

std::string I(std::int64_t v) { return std::to_string(v); }
std::string U(std::uint64_t v) { return std::to_string(v); }
std::string D(double v) { return FormatDouble(v); }

std::string Join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out;
}

std::vector<std::string> HeaderFields(const msgs::Header& h) {
  return {I(h.stamp_ns), CsvField(h.frame_id)};
}

/// The columns of the flattened types; empty for the others.
std::vector<std::string> Columns(MessageType type) {
  switch (type) {
    case MessageType::kTwist:
      return {"linear_x", "linear_y", "linear_z", "angular_x", "angular_y", "angular_z"};
    case MessageType::kPoseStamped:
      return {"stamp_ns", "frame_id", "x", "y", "yaw"};
    case MessageType::kOdometry:
      return {"stamp_ns", "frame_id", "child_frame_id", "x",         "y",         "yaw",
              "linear_x", "linear_y", "linear_z",       "angular_x", "angular_y", "angular_z"};
    case MessageType::kClock:
      return {"clock_ns"};
    case MessageType::kAgentDetections:
      return {"stamp_ns", "frame_id",       "detections", "id",     "x",
              "y",        "has_covariance", "cov_xx",     "cov_xy", "cov_yy"};
    case MessageType::kAgentBeliefs:
      return {"stamp_ns",    "frame_id", "detection_stamp_ns",
              "agents",      "id",       "x",
              "y",           "vx",       "vy",
              "cov_xx",      "cov_xy",   "cov_yy",
              "last_seen_ns"};
    case MessageType::kAgentStates:
      return {"stamp_ns", "frame_id", "agents", "id", "x", "y", "vx", "vy"};
    case MessageType::kTfMessage:
      return {"transforms", "stamp_ns", "frame_id", "child_frame_id", "x", "y", "yaw"};
    case MessageType::kPlanMsg:
      return {"stamp_ns",
              "frame_id",
              "iteration",
              "detection_stamp_ns",
              "dt",
              "robot_x",
              "robot_y",
              "robot_yaw",
              "horizon",
              "control0_v",
              "control0_w",
              "min_cost",
              "effective_samples"};
    case MessageType::kPlannerStatus:
      return {"stamp_ns",      "frame_id",           "iteration",      "state",
              "reason",        "detection_stamp_ns", "iteration_ns",   "samples",
              "samples_local", "samples_remote",     "missed_periods", "workers",
              "workers_alive"};
    default:
      return {};
  }
}

template <class Items, class Fn>
std::vector<std::string> PerItem(const std::string& prefix, const Items& items, std::size_t empty,
                                 Fn&& fn) {
  std::vector<std::string> rows;
  const std::string head = prefix + "," + U(items.size());
  if (items.empty()) rows.push_back(head + std::string(empty, ','));
  for (const auto& item : items) rows.push_back(head + "," + Join(fn(item)));
  return rows;
}

std::vector<std::string> FlatRows(MessageType type, const std::string& t, const std::any& any) {
  switch (type) {
    case MessageType::kTwist: {
      const auto& m = std::any_cast<const msgs::Twist&>(any);
      return {Join({t, D(m.linear.x()), D(m.linear.y()), D(m.linear.z()), D(m.angular.x()),
                    D(m.angular.y()), D(m.angular.z())})};
    }
    case MessageType::kPoseStamped: {
      const auto& m = std::any_cast<const msgs::PoseStamped&>(any);
      auto f = HeaderFields(m.header);
      return {Join({t, f[0], f[1], D(m.pose.x), D(m.pose.y), D(m.pose.yaw)})};
    }
    case MessageType::kOdometry: {
      const auto& m = std::any_cast<const msgs::Odometry&>(any);
      auto f = HeaderFields(m.header);
      const msgs::Twist& v = m.twist;
      return {Join({t, f[0], f[1], CsvField(m.child_frame_id), D(m.pose.x), D(m.pose.y),
                    D(m.pose.yaw), D(v.linear.x()), D(v.linear.y()), D(v.linear.z()),
                    D(v.angular.x()), D(v.angular.y()), D(v.angular.z())})};
    }
    case MessageType::kClock:
      return {Join({t, I(std::any_cast<const msgs::Clock&>(any).clock_ns)})};
    case MessageType::kAgentDetections: {
      const auto& m = std::any_cast<const msgs::AgentDetections&>(any);
      const auto f = HeaderFields(m.header);
      return PerItem(Join({t, f[0], f[1]}), m.detections, 7, [](const msgs::AgentDetection& d) {
        return std::vector<std::string>{U(d.id),
                                        D(d.position.x()),
                                        D(d.position.y()),
                                        d.has_covariance ? "1" : "0",
                                        D(d.covariance(0, 0)),
                                        D(d.covariance(0, 1)),
                                        D(d.covariance(1, 1))};
      });
    }
    case MessageType::kAgentBeliefs: {
      const auto& m = std::any_cast<const msgs::AgentBeliefs&>(any);
      const auto f = HeaderFields(m.header);
      return PerItem(Join({t, f[0], f[1], I(m.detection_stamp_ns)}), m.agents, 9,
                     [](const msgs::AgentBeliefMsg& a) {
                       return std::vector<std::string>{U(a.id),
                                                       D(a.position.x()),
                                                       D(a.position.y()),
                                                       D(a.velocity.x()),
                                                       D(a.velocity.y()),
                                                       D(a.covariance(0, 0)),
                                                       D(a.covariance(0, 1)),
                                                       D(a.covariance(1, 1)),
                                                       I(a.last_seen_ns)};
                     });
    }
    case MessageType::kAgentStates: {
      const auto& m = std::any_cast<const msgs::AgentStates&>(any);
      const auto f = HeaderFields(m.header);
      return PerItem(Join({t, f[0], f[1]}), m.agents, 5, [](const msgs::AgentState& a) {
        return std::vector<std::string>{U(a.id), D(a.position.x()), D(a.position.y()),
                                        D(a.velocity.x()), D(a.velocity.y())};
      });
    }
    case MessageType::kTfMessage: {
      const auto& m = std::any_cast<const msgs::TfMessage&>(any);
      return PerItem(t, m.transforms, 6, [](const msgs::TransformStamped& x) {
        const auto f = HeaderFields(x.header);
        return std::vector<std::string>{f[0],
                                        f[1],
                                        CsvField(x.child_frame_id),
                                        D(x.transform.x),
                                        D(x.transform.y),
                                        D(x.transform.yaw)};
      });
    }
    case MessageType::kPlanMsg: {
      const auto& m = std::any_cast<const msgs::PlanMsg&>(any);
      const auto f = HeaderFields(m.header);
      const bool has = m.controls.cols() > 0 && m.controls.rows() >= 2;
      return {Join({t, f[0], f[1], U(m.iteration), I(m.detection_stamp_ns), D(m.dt),
                    D(m.robot_state.x()), D(m.robot_state.y()), D(m.robot_state.z()),
                    I(m.controls.cols()), has ? D(m.controls(0, 0)) : "",
                    has ? D(m.controls(1, 0)) : "", D(m.min_cost), D(m.effective_samples)})};
    }
    case MessageType::kPlannerStatus: {
      const auto& m = std::any_cast<const msgs::PlannerStatus&>(any);
      const auto f = HeaderFields(m.header);
      std::size_t alive = 0;
      for (const msgs::WorkerHealth& w : m.workers) alive += w.alive ? 1 : 0;
      return {Join({t, f[0], f[1], U(m.iteration), StateName(m.state), CsvField(m.reason),
                    I(m.detection_stamp_ns), I(m.iteration_ns), U(m.samples), U(m.samples_local),
                    U(m.samples_remote), U(m.missed_periods), U(m.workers.size()), U(alive)})};
    }
    default:
      return {};
  }
}

}  // namespace

bool DecodeMessage(MessageType type, const std::vector<std::uint8_t>& data, std::any* message,
                   std::string* error) {
  return transport::DecodeFastDdsSample(type, data.data(), data.size(), message, error);
}

std::vector<std::uint8_t> EncodeMessage(MessageType type, const std::any& message) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire)                                       \
  case MessageType::k##domain: {                                                \
    const auto* m = std::any_cast<msgs::domain>(&message);                      \
    if (m == nullptr) throw std::invalid_argument("not a " #pkg "/msg/" #wire); \
    return transport::EncodeFastDdsSample(type, m);                             \
  }
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

std::string Describe(MessageType type, const std::any& message) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire)                  \
  case MessageType::k##domain: {                           \
    const auto* m = std::any_cast<msgs::domain>(&message); \
    return m == nullptr ? "?" : Text(*m);                  \
  }
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  return "?";
}

std::string FormatTime(std::int64_t ns) {
  const bool negative = ns < 0;
  const std::uint64_t magnitude =
      negative ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(magnitude / 1'000'000'000ULL),
                static_cast<unsigned long long>(magnitude % 1'000'000'000ULL));
  return buffer;
}

CsvFormat::CsvFormat(MessageType type) : type_(type), flattened_(!Columns(type).empty()) {}

std::string CsvFormat::Header() const {
  if (!flattened_) return "time_ns,bytes";
  std::vector<std::string> columns = Columns(type_);
  columns.insert(columns.begin(), "time_ns");
  return Join(columns);
}

std::vector<std::string> CsvFormat::Rows(std::int64_t time_ns, const std::any* message,
                                         std::size_t bytes) const {
  if (!flattened_ || message == nullptr) return {I(time_ns) + "," + U(bytes)};
  return FlatRows(type_, I(time_ns), *message);
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "nan";
  return std::string(buffer, end);
}

}  // namespace sigmaplan::bag
