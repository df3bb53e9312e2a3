#include "tests/wire/wire_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace sigmaplan::wire {
namespace {

// ---- tolerances of the checks (named: the test must be able to fail) ----

/// Sim: measured speed within this fraction of the commanded speed.
constexpr double kSpeedTolerance = 0.15;
/// Sim: measured direction within this angle of the commanded one.
constexpr double kSimDirectionToleranceDeg = 5.0;
/// Sim: the simulator holds a command this long, then stops the robot.
constexpr double kSimCommandTimeoutS = 0.5;
/// Sim: slack on that stop (a loaded machine, one step of 50 ms).
constexpr double kStopMarginS = 0.5;
/// Sim: positions closer than this are "the same place".
constexpr double kStillM = 1e-9;
/// |q| - 1 and the roll/pitch parts of a planar robot's quaternion.
constexpr double kQuaternionTolerance = 1e-6;
/// Planner: the mean of the last kCommandWindow non-zero cmd_vel within
/// kPlannerMeanToleranceDeg of the direction robot -> goal, and each of
/// them within kPlannerEachToleranceDeg (MPPI's commands scatter: single
/// ones were seen up to 35 deg off, means of 10 up to 12 deg; a swapped
/// x/y in Point or Vector3 puts them 90 deg off).
constexpr double kPlannerMeanToleranceDeg = 20.0;
constexpr double kPlannerEachToleranceDeg = 60.0;
constexpr int kCommandWindow = 10;
/// Planner: a command slower than this counts as a stop command.
constexpr double kZeroCommand = 1e-6;
constexpr double kPeriodS = 0.05;  ///< 20 Hz, as the services
constexpr double kGoalRepeatS = 1.0;
constexpr double kHoldS = 1.0;

constexpr double kPi = 3.14159265358979323846;
double Deg(double rad) { return rad * 180.0 / kPi; }

double SteadyS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Angle between two planar vectors [deg]; 180 when either is zero.
double AngleDeg(double ax, double ay, double bx, double by) {
  const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
  if (na == 0.0 || nb == 0.0) return 180.0;
  const double c = std::clamp((ax * bx + ay * by) / (na * nb), -1.0, 1.0);
  return Deg(std::acos(c));
}

double YawOf(const Quat& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

std::string Fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

/// Calls `tick` every kPeriodS until it returns true or `seconds` passed;
/// true if it returned true.
bool Every(double seconds, const std::function<bool()>& tick) {
  const double start = SteadyS();
  double next = start;
  while (true) {
    if (tick()) return true;
    if (SteadyS() - start >= seconds) return false;
    next += kPeriodS;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next - SteadyS())));
  }
}

int Fail(const std::string& reason) {
  std::cout << "FAIL: " << reason << std::endl;
  return 1;
}

// ---- --mode sim: drive the simulator, watch its odometry ----

struct Received {
  Odom odom;
  std::int64_t rx_ns;  ///< when this process took it
};

std::string Where(const Odom& o) {
  return Fmt("(%.4f, %.4f) at %.3f s", o.position.x, o.position.y, o.header.stamp_ns * 1e-9);
}

int RunSim(const Options& opt, Endpoints* io) {
  const double t0 = SteadyS();
  if (!Every(opt.match_timeout_s,
             [&] { return io->CmdVelMatched() > 0 && io->OdomMatched() > 0; })) {
    return Fail(
        Fmt("no match after %.0f s: cmd_vel readers %d, odom writers %d (is sigmaplan-sim "
            "running on domain %d with the same vendor, QoS and type names?)",
            opt.match_timeout_s, io->CmdVelMatched(), io->OdomMatched(), opt.domain));
  }
  std::cout << Fmt("matched: a cmd_vel reader and an odom writer after %.2f s\n", SteadyS() - t0);

  std::vector<Received> odom;
  auto take = [&] {
    Odom m;
    while (io->TakeOdom(&m)) odom.push_back({m, WallNs()});
  };
  // The robot at rest first: odometry without our commands.
  if (!Every(opt.match_timeout_s, [&] {
        take();
        return odom.size() >= 10;
      })) {
    return Fail(
        Fmt("%zu odom messages in %.0f s after the match (the simulator publishes at 20 Hz)",
            odom.size(), opt.match_timeout_s));
  }
  const Twist cmd{{opt.vx, opt.vy, 0.0}, {0.0, 0.0, 0.0}};
  const std::int64_t first_cmd_ns = WallNs();
  std::int64_t last_cmd_ns = first_cmd_ns;
  int commands = 0;
  Every(opt.drive_s, [&] {
    io->WriteCmdVel(cmd);
    last_cmd_ns = WallNs();
    ++commands;
    take();
    return false;
  });
  Every(opt.observe_s, [&] {
    take();
    return false;
  });
  const double speed_cmd = std::hypot(opt.vx, opt.vy);
  std::cout << Fmt(
      "sent: %d cmd_vel linear (%.3f, %.3f) m/s (%.3f m/s) at 20 Hz for %.1f s, then none\n",
      commands, opt.vx, opt.vy, speed_cmd, opt.drive_s);
  std::cout << Fmt("received: %zu odom, first %s, last %s\n", odom.size(),
                   Where(odom.front().odom).c_str(), Where(odom.back().odom).c_str());

  // Header, frames, stamps, orientation.
  for (size_t i = 0; i < odom.size(); ++i) {
    const Odom& o = odom[i].odom;
    if (o.header.frame_id != opt.frame_id) {
      return Fail("odom header.frame_id '" + o.header.frame_id + "', expected '" + opt.frame_id +
                  "'");
    }
    if (o.child_frame_id != opt.child_frame_id) {
      return Fail("odom child_frame_id '" + o.child_frame_id + "', expected '" +
                  opt.child_frame_id + "'");
    }
    if (i > 0 && o.header.stamp_ns <= odom[i - 1].odom.header.stamp_ns) {
      return Fail(Fmt("odom stamps not increasing: %lld ns after %lld ns",
                      static_cast<long long>(o.header.stamp_ns),
                      static_cast<long long>(odom[i - 1].odom.header.stamp_ns)));
    }
    // Same host, same clock: a stamp far from now is a wrong Time layout.
    if (std::abs(static_cast<double>(odom[i].rx_ns - o.header.stamp_ns)) > 5e9) {
      return Fail(Fmt("odom stamp %.3f s is %.1f s from the time it arrived",
                      o.header.stamp_ns * 1e-9, (odom[i].rx_ns - o.header.stamp_ns) * 1e-9));
    }
    const Quat& q = o.orientation;
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (std::abs(norm - 1.0) > kQuaternionTolerance || std::abs(q.x) > kQuaternionTolerance ||
        std::abs(q.y) > kQuaternionTolerance) {
      return Fail(
          Fmt("odom orientation (x %.6g, y %.6g, z %.6g, w %.6g) is not a unit rotation about z "
              "(|q| = %.9f)",
              q.x, q.y, q.z, q.w, norm));
    }
    const double yaw_error = std::remainder(YawOf(q) - opt.expect_yaw, 2.0 * kPi);
    if (std::abs(yaw_error) > kQuaternionTolerance) {
      return Fail(Fmt("odom yaw %.6f rad, expected %.6f (a single integrator keeps its heading)",
                      YawOf(q), opt.expect_yaw));
    }
  }
  std::cout << Fmt(
      "odom: header.frame_id '%s', child_frame_id '%s', %zu stamps increasing, unit "
      "quaternions (yaw %.3f rad)\n",
      opt.frame_id.c_str(), opt.child_frame_id.c_str(), odom.size(),
      YawOf(odom.back().odom.orientation));

  // At rest before the first command.
  std::vector<const Odom*> before, fit, after;
  const std::int64_t fit_from = first_cmd_ns + static_cast<std::int64_t>(opt.settle_s * 1e9);
  for (const Received& r : odom) {
    const std::int64_t t = r.odom.header.stamp_ns;
    if (t < first_cmd_ns) before.push_back(&r.odom);
    if (t >= fit_from && t <= last_cmd_ns) fit.push_back(&r.odom);
    if (t > last_cmd_ns) after.push_back(&r.odom);
  }
  auto distance = [](const Odom* a, const Odom* b) {
    return std::hypot(a->position.x - b->position.x, a->position.y - b->position.y);
  };
  if (before.size() < 2) return Fail("no odom before the first cmd_vel");
  if (distance(before.front(), before.back()) > kStillM) {
    return Fail("the robot moved before this node sent cmd_vel: " + Where(*before.front()) +
                " -> " + Where(*before.back()));
  }
  std::cout << "before cmd_vel: at rest at " << Where(*before.back()) << "\n";

  // Velocity while driven: displacement over stamp time.
  if (fit.size() < 10) {
    return Fail(Fmt("%zu odom messages while driven after the first %.1f s (expected about %.0f)",
                    fit.size(), opt.settle_s, (opt.drive_s - opt.settle_s) / kPeriodS));
  }
  const Odom& a = *fit.front();
  const Odom& b = *fit.back();
  const double dt = (b.header.stamp_ns - a.header.stamp_ns) * 1e-9;
  const double vx = (b.position.x - a.position.x) / dt;
  const double vy = (b.position.y - a.position.y) / dt;
  const double speed = std::hypot(vx, vy);
  const double direction_error = AngleDeg(vx, vy, opt.vx, opt.vy);
  const double speed_error = std::abs(speed - speed_cmd) / speed_cmd;
  std::cout << Fmt(
      "while driven: velocity (%.4f, %.4f) m/s over %.2f s (%zu odom): speed %.4f m/s, "
      "%.1f %% off (tolerance %.0f %%), direction %.2f deg off (tolerance %.1f deg)\n",
      vx, vy, dt, fit.size(), speed, 100.0 * speed_error, 100.0 * kSpeedTolerance, direction_error,
      kSimDirectionToleranceDeg);
  if (direction_error > kSimDirectionToleranceDeg) {
    return Fail(
        Fmt("the robot moves in direction (%.4f, %.4f), commanded (%.3f, %.3f): %.1f deg off", vx,
            vy, opt.vx, opt.vy, direction_error));
  }
  if (speed_error > kSpeedTolerance) {
    return Fail(Fmt("the robot moves at %.4f m/s, commanded %.4f m/s", speed, speed_cmd));
  }

  // Stopped after the last command: the last move, and stillness after.
  const double stop_by_s = kSimCommandTimeoutS + kStopMarginS;
  if (after.empty() || (after.back()->header.stamp_ns - last_cmd_ns) * 1e-9 < stop_by_s + 0.5) {
    return Fail(Fmt("odom watched for only %.2f s after the last cmd_vel",
                    after.empty() ? 0.0 : (after.back()->header.stamp_ns - last_cmd_ns) * 1e-9));
  }
  std::int64_t last_move_ns = last_cmd_ns;
  for (size_t i = 1; i < after.size(); ++i) {
    if (distance(after[i], after[i - 1]) > kStillM) last_move_ns = after[i]->header.stamp_ns;
  }
  const double stop_delay = (last_move_ns - last_cmd_ns) * 1e-9;
  const double coast = distance(after.front(), after.back());
  std::cout << Fmt(
      "after the last cmd_vel: last move %.3f s later (the simulator holds a command "
      "%.1f s; allowed %.1f s), %.3f m coasted, at rest at %s\n",
      stop_delay, kSimCommandTimeoutS, stop_by_s, coast, Where(*after.back()).c_str());
  if (stop_delay > stop_by_s) {
    return Fail(
        Fmt("the robot still moved %.3f s after the last cmd_vel (stop expected within %.1f s)",
            stop_delay, stop_by_s));
  }
  std::cout << Fmt(
      "PASS: odom moved at %.3f m/s (commanded %.3f m/s, %.1f %% off, %.2f deg off) and "
      "stopped %.2f s after cmd_vel ended\n",
      speed, speed_cmd, 100.0 * speed_error, direction_error, stop_delay);
  return 0;
}

// ---- --mode planner: be the robot (odom), RViz (goal_pose) and a tracker ----

struct Phase {
  bool reached{false};
  bool held{false};  ///< still towards the goal kHoldS later
  double after_s{0.0};
  double mean_x{0.0}, mean_y{0.0};
  double mean_deg{180.0};   ///< of the mean command, off the goal direction
  double worst_deg{180.0};  ///< of the worst single command
  int commands{0}, zero_commands{0};
};

int RunPlanner(const Options& opt, Endpoints* io) {
  const double t0 = SteadyS();
  if (!Every(opt.match_timeout_s, [&] {
        return io->OdomMatched() > 0 && io->GoalMatched() > 0 && io->DetectionsMatched() > 0 &&
               io->CmdVelMatched() > 0;
      })) {
    return Fail(
        Fmt("no match after %.0f s: odom readers %d, goal_pose readers %d, "
            "sigmaplan/detections readers %d, cmd_vel writers %d (are sigmaplan-planner and "
            "sigmaplan-estimator running on domain %d with the same vendor?)",
            opt.match_timeout_s, io->OdomMatched(), io->GoalMatched(), io->DetectionsMatched(),
            io->CmdVelMatched(), opt.domain));
  }
  std::cout << Fmt(
      "matched: odom, goal_pose and sigmaplan/detections readers, a cmd_vel writer "
      "after %.2f s\n",
      SteadyS() - t0);

  auto publish_inputs = [&] {
    const std::int64_t now = WallNs();
    Odom o;
    o.header = {now, opt.frame_id};
    o.child_frame_id = opt.child_frame_id;
    o.position = {opt.robot_x, opt.robot_y, 0.0};
    io->WriteOdom(o);
    io->WriteNoDetections({now, opt.frame_id});
  };
  // One goal: until the last kCommandWindow non-zero commands point towards
  // it (or phase_timeout_s), then for kHoldS more, at whose end they still
  // must.
  auto drive_to = [&](double gx, double gy) {
    Phase p;
    const double dx = gx - opt.robot_x, dy = gy - opt.robot_y;
    std::vector<Twist> window;
    const double start = SteadyS();
    double last_goal = -1e9;
    auto tick = [&] {
      publish_inputs();
      if (SteadyS() - last_goal >= kGoalRepeatS) {  // as a user clicking "2D Goal Pose" again
        PoseStamped g;
        g.header = {WallNs(), opt.frame_id};
        g.position = {gx, gy, 0.0};
        io->WriteGoal(g);
        last_goal = SteadyS();
      }
      Twist t;
      while (io->TakeCmdVel(&t)) {
        ++p.commands;
        if (std::hypot(t.linear.x, t.linear.y) <= kZeroCommand) {
          ++p.zero_commands;
          continue;
        }
        window.push_back(t);
        if (window.size() > static_cast<size_t>(kCommandWindow)) window.erase(window.begin());
      }
      if (window.size() < static_cast<size_t>(kCommandWindow)) return false;
      p.mean_x = p.mean_y = 0.0;
      p.worst_deg = 0.0;
      for (const Twist& w : window) {
        p.mean_x += w.linear.x / kCommandWindow;
        p.mean_y += w.linear.y / kCommandWindow;
        p.worst_deg = std::max(p.worst_deg, AngleDeg(w.linear.x, w.linear.y, dx, dy));
      }
      p.mean_deg = AngleDeg(p.mean_x, p.mean_y, dx, dy);
      return p.mean_deg <= kPlannerMeanToleranceDeg && p.worst_deg <= kPlannerEachToleranceDeg;
    };
    p.reached = Every(opt.phase_timeout_s, tick);
    p.after_s = SteadyS() - start;
    if (p.reached) {
      const int before = p.commands;
      Every(kHoldS, [&] {
        p.held = tick();
        return false;
      });
      p.held = p.held && p.commands > before;  // and new commands came
    }
    return p;
  };
  auto report = [&](const char* name, double gx, double gy, const Phase& p) {
    std::cout << Fmt(
        "goal %s (%.2f, %.2f) from the robot at (%.2f, %.2f): %s after %.2f s%s; last "
        "%d non-zero commands: mean (%.3f, %.3f) m/s, %.1f deg off the goal direction "
        "(tolerance %.0f deg), worst single one %.1f deg off (tolerance %.0f deg); "
        "%d cmd_vel, %d of them zero\n",
        name, gx, gy, opt.robot_x, opt.robot_y,
        p.reached ? "cmd_vel points towards it" : "NOT towards it", p.after_s,
        !p.reached ? ""
        : p.held   ? Fmt(" and %.0f s later", kHoldS).c_str()
                   : Fmt(", NOT %.0f s later", kHoldS).c_str(),
        kCommandWindow, p.mean_x, p.mean_y, p.mean_deg, kPlannerMeanToleranceDeg, p.worst_deg,
        kPlannerEachToleranceDeg, p.commands, p.zero_commands);
  };
  const double ax = opt.robot_x + opt.goal_dx, ay = opt.robot_y + opt.goal_dy;
  const Phase pa = drive_to(ax, ay);
  report("A", ax, ay, pa);
  if (!pa.reached || !pa.held) {
    return Fail(pa.commands == 0 ? "no cmd_vel from the planner"
                : !pa.reached    ? Fmt("cmd_vel does not point towards goal A within %.0f s",
                                       opt.phase_timeout_s)
                                 : "cmd_vel turned away from goal A again");
  }
  const double bx = opt.robot_x - opt.goal_dx, by = opt.robot_y - opt.goal_dy;
  const Phase pb = drive_to(bx, by);
  report("B", bx, by, pb);
  if (!pb.reached || !pb.held) {
    return Fail(!pb.reached
                    ? Fmt("cmd_vel did not turn towards goal B (the other side) within %.0f s",
                          opt.phase_timeout_s)
                    : "cmd_vel turned away from goal B again");
  }
  std::cout << Fmt(
      "PASS: cmd_vel towards goal A after %.2f s (mean (%.2f, %.2f) m/s, %.1f deg off), "
      "turned around towards goal B after %.2f s (mean (%.2f, %.2f) m/s, %.1f deg off)\n",
      pa.after_s, pa.mean_x, pa.mean_y, pa.mean_deg, pb.after_s, pb.mean_x, pb.mean_y, pb.mean_deg);
  return 0;
}

// ---- --mode graph: the ROS 2 graph as `ros2 node list` / `ros2 node info` see it ----

/// "01.0f.3a....": bytes as `ros2 topic info -v` prints a gid.
template <size_t N>
std::string Hex(const std::array<std::uint8_t, N>& bytes, size_t n = N) {
  std::string out;
  for (size_t i = 0; i < n; ++i) out += Fmt(i == 0 ? "%02x" : ".%02x", bytes[i]);
  return out;
}
std::string Hex(const Guid& g) { return Hex(g.bytes); }

/// The GUID in a gid; false unless its last 8 bytes are zero (rmw's form).
bool GuidOfGid(const Gid& gid, Guid* guid) {
  std::copy(gid.begin(), gid.begin() + guid->bytes.size(), guid->bytes.begin());
  return std::all_of(gid.begin() + guid->bytes.size(), gid.end(),
                     [](std::uint8_t b) { return b == 0; });
}

/// A gid: its GUID's bytes, all 24 where the last 8 are not zero.
std::string HexGid(const Gid& gid) {
  Guid guid;
  return GuidOfGid(gid, &guid) ? Hex(guid) : Hex(gid);
}

/// Entities of one participant share its 12-byte GUID prefix.
bool SamePrefix(const Guid& a, const Guid& b) {
  return std::equal(a.bytes.begin(), a.bytes.begin() + 12, b.bytes.begin());
}

std::string FullName(const NodeEntitiesInfo& n) {
  return (n.node_namespace == "/" ? "" : n.node_namespace) + "/" + n.node_name;
}

/// "rt/cmd_vel" -> "/cmd_vel" (rmw's prefix of ROS topics); other DDS
/// topics as they are.
std::string RosTopicName(const std::string& dds) {
  return dds.rfind("rt/", 0) == 0 ? dds.substr(2) : dds;
}

/// "geometry_msgs::msg::dds_::Twist_" -> "geometry_msgs/msg/Twist"; others
/// as they are.
std::string RosTypeName(const std::string& dds) {
  const std::string dds_ = "::msg::dds_::";
  const size_t at = dds.find(dds_);
  if (at == std::string::npos || dds.empty() || dds.back() != '_') return dds;
  return dds.substr(0, at) + "/msg/" +
         dds.substr(at + dds_.size(), dds.size() - at - dds_.size() - 1);
}

/// What the checks look at: ros_discovery_info and DDS discovery, indexed.
struct Graph {
  std::map<Gid, ParticipantEntitiesInfo> announced;  ///< the latest sample per participant gid
  std::set<Guid> participants;
  std::map<Guid, DiscoveredEndpoint> endpoints;
};

bool Discovered(const Graph& g, const Gid& participant_gid) {
  Guid guid;
  return GuidOfGid(participant_gid, &guid) && g.participants.count(guid) > 0;
}

struct AnnouncedNode {
  const ParticipantEntitiesInfo* participant{nullptr};
  const NodeEntitiesInfo* node{nullptr};
};

/// The node /name; one of a discovered participant first (a participant
/// that went away leaves its last announcement behind here).
AnnouncedNode FindNode(const Graph& g, const std::string& name) {
  AnnouncedNode found;
  for (const auto& [gid, p] : g.announced) {
    for (const NodeEntitiesInfo& n : p.node_entities_info_seq) {
      if (n.node_namespace != "/" || n.node_name != name) continue;
      if (found.node == nullptr || Discovered(g, gid)) found = {&p, &n};
    }
  }
  return found;
}

/// The nodes announced, "/a, /b" ("none").
std::string NodeList(const Graph& g) {
  std::string out;
  for (const auto& [gid, p] : g.announced) {
    for (const NodeEntitiesInfo& n : p.node_entities_info_seq) {
      out += (out.empty() ? "" : ", ") + FullName(n);
    }
  }
  return out.empty() ? "none" : out;
}

/// What is wrong with the graph now; nothing once every expectation holds.
std::vector<std::string> GraphProblems(const Options& opt, const Graph& g) {
  std::vector<std::string> problems;
  // Always: every gid in rmw's form (16 GUID bytes, 8 zeros), and every
  // entity a node lists one of the participant announcing it (rmw lists
  // only its own participant's readers and writers).
  for (const auto& [gid, p] : g.announced) {
    Guid participant;
    if (!GuidOfGid(p.gid, &participant)) {
      problems.push_back("participant gid " + Hex(p.gid) +
                         " on ros_discovery_info is not 16 GUID bytes followed by 8 zeros");
    }
    for (const NodeEntitiesInfo& n : p.node_entities_info_seq) {
      for (const bool writer : {false, true}) {
        const char* kind = writer ? "writer" : "reader";
        for (const Gid& e : writer ? n.writer_gid_seq : n.reader_gid_seq) {
          Guid guid;
          if (!GuidOfGid(e, &guid)) {
            problems.push_back(Fmt("node %s lists %s gid %s: not 16 GUID bytes followed by 8 zeros",
                                   FullName(n).c_str(), kind, Hex(e).c_str()));
            continue;
          }
          if (!SamePrefix(guid, participant)) {
            problems.push_back(
                Fmt("node %s lists %s gid %s, not an entity of its participant %s (GUID prefix "
                    "differs)",
                    FullName(n).c_str(), kind, Hex(guid).c_str(), Hex(participant).c_str()));
          }
          const auto it = g.endpoints.find(guid);
          if (it != g.endpoints.end() && it->second.writer != writer) {
            problems.push_back(Fmt("node %s lists %s %s as a %s; discovery has it as a %s on %s",
                                   FullName(n).c_str(), kind, Hex(guid).c_str(), kind,
                                   it->second.writer ? "writer" : "reader",
                                   it->second.topic.c_str()));
          }
        }
      }
    }
  }
  for (const std::string& name : opt.expect_nodes) {
    const AnnouncedNode a = FindNode(g, name);
    if (a.node == nullptr) {
      problems.push_back(
          Fmt("no node %s announced on ros_discovery_info (participants discovered: %zu, endpoints "
              "discovered: %zu, ros_discovery_info from %zu participants; nodes announced: %s)",
              name.c_str(), g.participants.size(), g.endpoints.size(), g.announced.size(),
              NodeList(g).c_str()));
    } else if (!Discovered(g, a.participant->gid)) {
      problems.push_back(
          Fmt("node /%s announced by participant gid %s, which is not the GUID of a discovered "
              "participant (%zu discovered)",
              name.c_str(), HexGid(a.participant->gid).c_str(), g.participants.size()));
    }
  }
  for (const bool writer : {true, false}) {
    const char* kind = writer ? "writer" : "reader";
    for (const EntityExpectation& x : writer ? opt.expect_writers : opt.expect_readers) {
      const AnnouncedNode a = FindNode(g, x.node);
      if (a.node == nullptr) {
        problems.push_back(Fmt("--expect-%s %s=%s: no node %s announced", kind, x.node.c_str(),
                               x.topic.c_str(), x.node.c_str()));
        continue;
      }
      const std::vector<Gid>& gids = writer ? a.node->writer_gid_seq : a.node->reader_gid_seq;
      std::set<std::string> topics;
      size_t unknown = 0;
      bool found = false;
      for (const Gid& e : gids) {
        Guid guid;
        GuidOfGid(e, &guid);
        const auto it = g.endpoints.find(guid);
        if (it == g.endpoints.end() || it->second.writer != writer) {
          ++unknown;
          continue;
        }
        topics.insert(it->second.topic);
        found = found || it->second.topic == x.topic;
      }
      if (!found) {
        std::string list;
        for (const std::string& t : topics) list += (list.empty() ? "" : ", ") + t;
        problems.push_back(Fmt(
            "node /%s lists no discovered %s on %s (of its %zu %s gids, %zu are discovered %ss, "
            "on [%s]; %zu are not)",
            x.node.c_str(), kind, x.topic.c_str(), gids.size(), kind, gids.size() - unknown, kind,
            list.c_str(), unknown));
      }
    }
  }
  return problems;
}

/// As `ros2 node info` for every announced node: its topics, resolved from
/// its gids by discovery (topic: type, sorted, each once; a reader gid only
/// to a discovered reader, as GraphCache), and the gids left unresolved.
void PrintGraph(const Options& opt, const Graph& g) {
  size_t nodes = 0;
  for (const auto& [gid, p] : g.announced) nodes += p.node_entities_info_seq.size();
  std::cout << Fmt(
      "ros_discovery_info: %zu participants announcing %zu nodes; discovery: %zu participants, "
      "%zu endpoints\n",
      g.announced.size(), nodes, g.participants.size(), g.endpoints.size());
  for (const auto& [gid, p] : g.announced) {
    const std::string from =
        "participant " + HexGid(gid) + (Discovered(g, gid) ? "" : ", not discovered");
    if (p.node_entities_info_seq.empty()) std::cout << "(no nodes: " << from << ")\n";
    for (const NodeEntitiesInfo& n : p.node_entities_info_seq) {
      std::cout << FullName(n) << "  (" << from << ")\n";
      for (const bool writer : {false, true}) {
        std::set<std::string> topics;
        std::vector<std::string> unknown;
        for (const Gid& e : writer ? n.writer_gid_seq : n.reader_gid_seq) {
          Guid guid;
          GuidOfGid(e, &guid);
          const auto it = g.endpoints.find(guid);
          if (it == g.endpoints.end()) {
            unknown.push_back(HexGid(e) + ": not discovered");
          } else if (it->second.writer != writer) {
            unknown.push_back(HexGid(e) + ": discovered as a " +
                              (it->second.writer ? "writer" : "reader") + " on " +
                              it->second.topic);
          } else {
            topics.insert(RosTopicName(it->second.topic) + ": " + RosTypeName(it->second.type));
          }
        }
        std::cout << (writer ? "  Publishers:\n" : "  Subscribers:\n");
        for (const std::string& t : topics) std::cout << "    " << t << "\n";
        for (const std::string& u : unknown) std::cout << "    (gid " << u << ")\n";
      }
    }
  }
  if (!opt.verbose) return;
  // Discovery itself, by participant (an endpoint's participant may be
  // gone or not yet discovered: those come last).
  std::set<Guid> listed;
  auto endpoints_of = [&](const Guid* participant) {
    for (const auto& [guid, e] : g.endpoints) {
      if (participant ? !SamePrefix(guid, *participant) : listed.count(guid) > 0) continue;
      listed.insert(guid);
      std::cout << Fmt("  %s %s %s [%s]\n", e.writer ? "writer" : "reader", Hex(guid).c_str(),
                       e.topic.c_str(), e.type.c_str());
    }
  };
  for (const Guid& p : g.participants) {
    std::cout << "discovered participant " << Hex(p) << "\n";
    endpoints_of(&p);
  }
  if (listed.size() < g.endpoints.size()) {
    std::cout << "discovered endpoints of no discovered participant:\n";
    endpoints_of(nullptr);
  }
}

int RunGraph(const Options& opt, Endpoints* io) {
  const double t0 = SteadyS();
  Graph g;
  std::vector<std::string> problems;
  size_t samples = 0;
  const bool ok = Every(opt.match_timeout_s, [&] {
    // ros_discovery_info before discovery: whoever sent a sample is then
    // discovered already, unless gone.
    for (ParticipantEntitiesInfo m; io->TakeParticipantInfo(&m); m = {}) {
      ++samples;
      if (opt.verbose) {
        std::cout << Fmt("ros_discovery_info at %.2f s from %s: %zu nodes\n", SteadyS() - t0,
                         HexGid(m.gid).c_str(), m.node_entities_info_seq.size());
      }
      g.announced[m.gid] = std::move(m);
    }
    const Discovery d = io->Discovered();
    g.participants = std::set<Guid>(d.participants.begin(), d.participants.end());
    g.endpoints.clear();
    for (const DiscoveredEndpoint& e : d.endpoints) g.endpoints[e.guid] = e;
    problems = GraphProblems(opt, g);
    return problems.empty();
  });
  std::cout << Fmt("%s after %.2f s, %zu ros_discovery_info samples:\n",
                   ok ? "every expectation holds" : "NOT every expectation holds", SteadyS() - t0,
                   samples);
  PrintGraph(opt, g);
  if (!ok) {
    for (const std::string& p : problems) std::cout << "problem: " << p << "\n";
    return Fail(problems.front() +
                (problems.size() > 1 ? Fmt(" (and %zu more problems above)", problems.size() - 1)
                                     : std::string()) +
                Fmt(" after %.0f s", opt.match_timeout_s));
  }
  size_t gids = 0;
  for (const auto& [gid, p] : g.announced) {
    for (const NodeEntitiesInfo& n : p.node_entities_info_seq) {
      gids += n.reader_gid_seq.size() + n.writer_gid_seq.size();
    }
  }
  std::string nodes;
  for (const std::string& n : opt.expect_nodes) nodes += (nodes.empty() ? "/" : ", /") + n;
  std::cout << Fmt(
      "PASS: nodes %s announced by discovered participants, %zu expected writers and %zu "
      "readers listed, all %zu gids listed are GUIDs of the announcing participant\n",
      nodes.empty() ? "(none expected)" : nodes.c_str(), opt.expect_writers.size(),
      opt.expect_readers.size(), gids);
  return 0;
}

// ---- --mode map: a late reader of the simulator's map ----

int RunMap(const Options& opt, Endpoints* io) {
  const double t0 = SteadyS();
  OccupancyGrid m;
  bool got = false;
  if (!Every(opt.match_timeout_s, [&] {
        got = got || io->TakeMap(&m);
        return got;
      })) {
    return Fail(
        Fmt("no map within %.0f s (matched writers: %d; is sigmaplan-sim running on "
            "domain %d with a map, transient local?)",
            opt.match_timeout_s, io->MapMatched(), opt.domain));
  }
  std::size_t occupied = 0, unknown = 0;
  for (const std::int8_t v : m.data) {
    if (v == 100) ++occupied;
    if (v == -1) ++unknown;
    if (v != -1 && (v < 0 || v > 100)) return Fail(Fmt("a cell is %d", static_cast<int>(v)));
  }
  std::cout << Fmt(
      "map after %.2f s: %u x %u cells of %.3f m at (%.3f, %.3f) in '%s', %zu "
      "occupied, %zu unknown\n",
      SteadyS() - t0, m.width, m.height, static_cast<double>(m.resolution), m.origin_position.x,
      m.origin_position.y, m.header.frame_id.c_str(), occupied, unknown);
  if (m.data.size() != static_cast<std::size_t>(m.width) * m.height) {
    return Fail(Fmt("%zu cells for %u x %u", m.data.size(), m.width, m.height));
  }
  if (m.header.frame_id != opt.frame_id) {
    return Fail("frame '" + m.header.frame_id + "', expected '" + opt.frame_id + "'");
  }
  if ((opt.map_width != 0 && m.width != opt.map_width) ||
      (opt.map_height != 0 && m.height != opt.map_height)) {
    return Fail(Fmt("expected %u x %u cells", opt.map_width, opt.map_height));
  }
  if (!(m.resolution > 0.0f) || m.origin_orientation.w != 1.0 || occupied == 0) {
    return Fail("not the world's map: a resolution > 0, no rotation and walls expected");
  }
  std::cout << "PASS: a late transient-local reader got the map\n";
  return 0;
}

// ---- command line ----

const char* const kUsage =
    "  --domain N            DDS domain (required)\n"
    "  --mode sim|planner|graph|map  sim: drive sigmaplan-sim by cmd_vel and check its odom;\n"
    "                        planner: publish odom, goal_pose and empty detections to\n"
    "                        sigmaplan-planner/-estimator and check its cmd_vel;\n"
    "                        graph: read ros_discovery_info and DDS discovery and check\n"
    "                        the ROS 2 nodes as `ros2 node info` sees them; map: read\n"
    "                        map as a late transient-local reader and check it (required)\n"
    "  --map-size WxH        map: the cells expected (any)\n"
    "  --match-timeout S     wait this long for the service's endpoints; graph: until\n"
    "                        every expectation holds (30)\n"
    "  --vx V --vy V         sim: commanded linear.x, linear.y [m/s] (0.6, -0.4)\n"
    "  --drive S             sim: publish cmd_vel this long (4)\n"
    "  --settle S            sim: leave the first S s of driving out of the speed fit (1)\n"
    "  --observe S           sim: watch odom this long after the last cmd_vel (2.5)\n"
    "  --expect-yaw RAD      sim: the robot's heading in odom (0)\n"
    "  --frame-id F          header.frame_id (map)\n"
    "  --child-frame-id F    odom child_frame_id (base_link)\n"
    "  --robot-x X --robot-y Y  planner: the robot's position in odom (-4, 4)\n"
    "  --goal-dx DX --goal-dy DY  planner: goal A at robot + (DX, DY), then goal B at\n"
    "                        robot - (DX, DY) (3, 0)\n"
    "  --phase-timeout S     planner: per goal (30)\n"
    "  --expect-node NAME    graph: node /NAME is announced by a discovered participant\n"
    "                        (repeatable)\n"
    "  --expect-writer NAME=TOPIC  graph: node NAME lists a discovered writer on the DDS\n"
    "                        topic TOPIC, e.g. rt/cmd_vel (repeatable)\n"
    "  --expect-reader NAME=TOPIC  graph: the same for a reader (repeatable)\n"
    "  --verbose             graph: also print every discovered participant and endpoint\n"
    "                        and each ros_discovery_info sample\n"
    "Graph mode always checks that every gid a node lists is a GUID (16 bytes, 8 zeros)\n"
    "of the participant announcing it.\n"
    "Exit status: 0 pass, 1 fail (the reason on the last line), 2 bad arguments.\n";

[[noreturn]] void Usage(const char* program, const std::string& error) {
  std::ostream& out = error.empty() ? std::cout : std::cerr;
  if (!error.empty()) out << program << ": " << error << "\n";
  out << "usage: " << program << " --domain N --mode sim|planner|graph|map [options]\n" << kUsage;
  std::exit(error.empty() ? 0 : 2);
}

double Number(const char* program, const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    Usage(program, flag + ": not a number: '" + text + "'");
  }
  return v;
}

/// NAME=TOPIC of --expect-writer / --expect-reader.
EntityExpectation Expectation(const char* program, const std::string& flag,
                              const std::string& value) {
  const size_t eq = value.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) {
    Usage(program, flag + ": NAME=TOPIC, got '" + value + "'");
  }
  return {value.substr(0, eq), value.substr(eq + 1)};
}

}  // namespace

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kSim:
      return "sim";
    case Mode::kPlanner:
      return "planner";
    case Mode::kGraph:
      return "graph";
    case Mode::kMap:
      return "map";
  }
  return "?";
}

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void SplitStamp(std::int64_t ns, std::int32_t* sec, std::uint32_t* nanosec) {
  std::int64_t s = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --s;
  }
  *sec = static_cast<std::int32_t>(s);
  *nanosec = static_cast<std::uint32_t>(rem);
}

std::int64_t JoinStamp(std::int32_t sec, std::uint32_t nanosec) {
  return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec;
}

Options ParseOptions(int argc, char** argv, const char* program) {
  Options o;
  bool have_mode = false;
  std::map<std::string, double*> numbers{{"--match-timeout", &o.match_timeout_s},
                                         {"--vx", &o.vx},
                                         {"--vy", &o.vy},
                                         {"--drive", &o.drive_s},
                                         {"--settle", &o.settle_s},
                                         {"--observe", &o.observe_s},
                                         {"--expect-yaw", &o.expect_yaw},
                                         {"--robot-x", &o.robot_x},
                                         {"--robot-y", &o.robot_y},
                                         {"--goal-dx", &o.goal_dx},
                                         {"--goal-dy", &o.goal_dy},
                                         {"--phase-timeout", &o.phase_timeout_s}};
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") Usage(program, "");
    if (flag == "--verbose") {
      o.verbose = true;
      continue;
    }
    if (i + 1 >= argc) Usage(program, flag + ": needs a value");
    const std::string value = argv[++i];
    if (flag == "--domain") {
      const double d = Number(program, flag, value);
      if (d < 0 || d > 232 || d != std::floor(d)) Usage(program, "--domain: must be 0..232");
      o.domain = static_cast<int>(d);
    } else if (flag == "--mode") {
      if (value != "sim" && value != "planner" && value != "graph" && value != "map") {
        Usage(program, "--mode: sim, planner, graph or map");
      }
      o.mode = value == "sim"       ? Mode::kSim
               : value == "planner" ? Mode::kPlanner
               : value == "graph"   ? Mode::kGraph
                                    : Mode::kMap;
      have_mode = true;
    } else if (flag == "--map-size") {
      unsigned w = 0, h = 0;
      char rest = 0;
      if (std::sscanf(value.c_str(), "%ux%u%c", &w, &h, &rest) != 2) {
        Usage(program, "--map-size: WxH, got '" + value + "'");
      }
      o.map_width = w;
      o.map_height = h;
    } else if (flag == "--expect-node") {
      if (value.empty() || value.find('/') != std::string::npos) {
        Usage(program, "--expect-node: a node name without namespace, got '" + value + "'");
      }
      o.expect_nodes.push_back(value);
    } else if (flag == "--expect-writer") {
      o.expect_writers.push_back(Expectation(program, flag, value));
    } else if (flag == "--expect-reader") {
      o.expect_readers.push_back(Expectation(program, flag, value));
    } else if (flag == "--frame-id") {
      o.frame_id = value;
    } else if (flag == "--child-frame-id") {
      o.child_frame_id = value;
    } else if (numbers.count(flag)) {
      *numbers[flag] = Number(program, flag, value);
    } else {
      Usage(program, "unknown flag " + flag);
    }
  }
  if (o.domain < 0) Usage(program, "--domain is required");
  if (!have_mode) Usage(program, "--mode is required");
  if (std::hypot(o.vx, o.vy) <= 0.0) Usage(program, "--vx, --vy: the command must not be zero");
  if (o.drive_s <= o.settle_s + 1.0)
    Usage(program, "--drive must exceed --settle by more than 1 s");
  if (std::hypot(o.goal_dx, o.goal_dy) < 0.5)
    Usage(program, "--goal-dx, --goal-dy: at least 0.5 m");
  const bool expectations =
      !o.expect_nodes.empty() || !o.expect_writers.empty() || !o.expect_readers.empty();
  // Graph mode passes once every expectation holds: without any it would
  // pass at once, having checked nothing.
  if (o.mode == Mode::kGraph && !expectations) {
    Usage(program, "--mode graph needs --expect-node, --expect-writer or --expect-reader");
  }
  if (o.mode != Mode::kGraph && (expectations || o.verbose)) {
    Usage(program, "--expect-* and --verbose are for --mode graph");
  }
  return o;
}

int Run(const Options& options, Endpoints* endpoints) {
  try {
    switch (options.mode) {
      case Mode::kSim:
        return RunSim(options, endpoints);
      case Mode::kPlanner:
        return RunPlanner(options, endpoints);
      case Mode::kGraph:
        return RunGraph(options, endpoints);
      case Mode::kMap:
        return RunMap(options, endpoints);
    }
    return Fail("unknown mode");
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
}

}  // namespace sigmaplan::wire
