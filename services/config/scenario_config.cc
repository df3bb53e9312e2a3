#include "services/config/scenario_config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "idl/config/scenario.pb.h"
#include "predictor/walls.h"
#include "services/config/config_node.h"
#include "services/config/map_file.h"
#include "services/config/scenario_family.h"
#include "services/config/text_format_errors.h"

namespace sigmaplan {
namespace {

namespace pb = google::protobuf;
namespace cfg = sigmaplan::config;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;
using ParseLocation = pb::TextFormat::ParseLocation;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxMonteCarloParticles = 1000000;
constexpr int kMaxWallPoints = 100000;  ///< per wall
/// [m] around the walls in the grid drawn for them without a map: beyond
/// the people's influence radius and the barriers' range of the profiles.
constexpr double kWallGridMargin = 3.0;

using config_detail::kMaxPosition;
using config_detail::Node;
using config_detail::Show;

enum class Rule { kFinite, kPositive, kNonNegative, kPosition };

double CheckDouble(const Node& node, const char* name, double value, Rule rule) {
  if (!std::isfinite(value)) {
    node.Fail(name, "must be finite, got " + Show(value));
  }
  if (rule == Rule::kPositive && !(value > 0.0)) {
    node.Fail(name, "must be > 0, got " + Show(value));
  }
  if (rule == Rule::kNonNegative && !(value >= 0.0)) {
    node.Fail(name, "must be >= 0, got " + Show(value));
  }
  if (rule == Rule::kPosition && std::abs(value) > kMaxPosition) {
    node.Fail(name, "must be within 1e6 m of the origin, got " + Show(value));
  }
  return value;
}

int CheckInt(const Node& node, const char* name, int value, int minimum,
             int maximum = std::numeric_limits<int>::max()) {
  if (value < minimum) {
    node.Fail(name, (minimum == 1 ? std::string("must be > 0") : "must be >= " + Show(minimum)) +
                        ", got " + Show(value));
  }
  if (value > maximum) node.Fail(name, "must be <= " + Show(maximum) + ", got " + Show(value));
  return value;
}

/// The value an enum field maps to in `table` (proto value, ours); any other
/// value (the UNSPECIFIED zero, or a number with no name) fails with the
/// accepted names: "must be A or B, got X".
template <typename ProtoEnum, typename Ours>
Ours MapEnum(const Node& node, const char* name, ProtoEnum value,
             std::initializer_list<std::pair<ProtoEnum, Ours>> table) {
  const pb::EnumDescriptor* enums = pb::GetEnumDescriptor<ProtoEnum>();
  std::string accepted;
  size_t i = 0;
  for (const auto& [proto, ours] : table) {
    if (proto == value) return ours;
    accepted += (i == 0 ? "" : (i + 1 == table.size() ? " or " : ", ")) +
                enums->FindValueByNumber(proto)->name();
    ++i;
  }
  const pb::EnumValueDescriptor* got = enums->FindValueByNumber(value);
  node.Fail(name, "must be " + accepted + ", got " +
                      (got != nullptr ? got->name() : Show(static_cast<int>(value))));
}

// Copy a set scalar after checking it: `dest` keeps its default otherwise.
#define SP_DOUBLE(node, msg, field, rule, dest)                    \
  do {                                                             \
    if ((msg).has_##field()) {                                     \
      (dest) = CheckDouble((node), #field, (msg).field(), (rule)); \
    }                                                              \
  } while (false)
#define SP_INT(node, msg, field, minimum, dest)                    \
  do {                                                             \
    if ((msg).has_##field()) {                                     \
      (dest) = CheckInt((node), #field, (msg).field(), (minimum)); \
    }                                                              \
  } while (false)
#define SP_INT_RANGE(node, msg, field, minimum, maximum, dest)                \
  do {                                                                        \
    if ((msg).has_##field()) {                                                \
      (dest) = CheckInt((node), #field, (msg).field(), (minimum), (maximum)); \
    }                                                                         \
  } while (false)
#define SP_BOOL(msg, field, dest) \
  do {                            \
    if ((msg).has_##field()) {    \
      (dest) = (msg).field();     \
    }                             \
  } while (false)

Eigen::Vector2d ReadVec2(const Node& node, const cfg::Vec2& v, Rule rule) {
  if (!v.has_x()) {
    node.Fail("x", "must be set");
  }
  if (!v.has_y()) {
    node.Fail("y", "must be set");
  }
  return {CheckDouble(node, "x", v.x(), rule), CheckDouble(node, "y", v.y(), rule)};
}

// --- variants ---------------------------------------------------------------

bool ParseVariantName(const std::string& name, PredictionConfig* out) {
  if (name == "ecut-aware") {
    out->variant = PredictionVariant::kEcutAware;
  } else if (name == "ecut-mean") {
    out->variant = PredictionVariant::kEcutMean;
  } else if (name == "ecut-unaware") {
    out->variant = PredictionVariant::kEcutUnaware;
  } else if (name == "const-velocity") {
    out->variant = PredictionVariant::kConstVelocity;
  } else if (name.rfind("mc-", 0) == 0) {
    const std::string digits = name.substr(3);
    if (digits.empty() || digits.size() > 7) {
      return false;
    }
    for (char c : digits) {
      if (c < '0' || c > '9') {
        return false;
      }
    }
    const int k = std::stoi(digits);
    if (k < 1 || k > kMaxMonteCarloParticles) {
      return false;
    }
    out->variant = PredictionVariant::kMonteCarlo;
    out->mc_particles = k;
  } else {
    return false;
  }
  return true;
}

// --- sections ---------------------------------------------------------------

Wall ReadWall(const Node& node, const cfg::Wall& m) {
  Wall wall;
  wall.closed = m.closed();
  SP_DOUBLE(node, m, thickness, Rule::kNonNegative, wall.thickness);
  const int least = wall.closed ? 3 : 2;
  if (m.points_size() < least) {
    node.Fail("points", "has " + std::to_string(m.points_size()) + " points, at least " +
                            std::to_string(least) + (wall.closed ? " for a closed wall" : ""));
  }
  if (m.points_size() > kMaxWallPoints) {
    node.Fail("points", "has " + std::to_string(m.points_size()) + " points, at most " +
                            std::to_string(kMaxWallPoints));
  }
  for (int i = 0; i < m.points_size(); ++i) {
    wall.points.push_back(
        ReadVec2(node.Child(m.points(i), "points", i), m.points(i), Rule::kPosition));
  }
  return wall;
}

void ReadWorld(const Node& node, const cfg::World& w, const std::string& source_name, Scenario* s) {
  std::optional<OccupancyGrid> grid;
  if (w.has_map()) {
    if (w.map().empty()) node.Fail("map", "must name a map_server YAML file");
    std::filesystem::path path = w.map();
    if (path.is_relative()) path = std::filesystem::path(source_name).parent_path() / path;
    s->map_file = path.string();
    try {
      grid = LoadMapFile(path.string());
    } catch (const std::invalid_argument& e) {
      node.Fail("map", e.what());
    }
  }
  if (w.has_wall_resolution() && grid.has_value()) {
    node.Fail("wall_resolution", "applies only without a map (walls are drawn into the map)");
  }
  double resolution = 0.05;
  SP_DOUBLE(node, w, wall_resolution, Rule::kPositive, resolution);
  if (resolution < 0.01 || resolution > 1.0) {
    node.Fail("wall_resolution", "must be in [0.01, 1] m, got " + Show(resolution));
  }
  std::vector<Wall> walls;
  for (int i = 0; i < w.walls_size(); ++i) {
    const Node wn = node.Child(w.walls(i), "walls", i);
    walls.push_back(ReadWall(wn, w.walls(i)));
    if (grid.has_value()) {
      const Eigen::Vector2d lo = grid->origin;
      const Eigen::Vector2d hi = lo + grid->resolution * Eigen::Vector2d(grid->width, grid->height);
      for (int k = 0; k < static_cast<int>(walls.back().points.size()); ++k) {
        const Eigen::Vector2d& p = walls.back().points[k];
        if (p.x() < lo.x() || p.y() < lo.y() || p.x() > hi.x() || p.y() > hi.y()) {
          wn.Fail("points", "(" + Show(p.x()) + ", " + Show(p.y()) + ") lies outside the map", k);
        }
      }
    }
  }
  if (!walls.empty() && !grid.has_value()) {
    try {
      grid = GridAround(walls, resolution, kWallGridMargin);
    } catch (const std::invalid_argument& e) {
      node.Fail("walls", e.what());
    }
  }
  if (grid.has_value()) {
    s->planner.cost.map = MapDistanceField(&*grid, walls);
    s->grid = std::make_shared<const OccupancyGrid>(std::move(*grid));
  }
  s->walls = std::move(walls);
  if (w.obstacles_size() == 0) {
    return;
  }
  std::vector<Circle>* obstacles = &s->obstacles;
  obstacles->clear();
  for (int i = 0; i < w.obstacles_size(); ++i) {
    const cfg::Circle& c = w.obstacles(i);
    const Node on = node.Child(c, "obstacles", i);
    Circle circle;
    if (!c.has_center()) {
      on.Fail("center", "must be set");
    }
    circle.center = ReadVec2(on.Child(c.center(), "center"), c.center(), Rule::kPosition);
    SP_DOUBLE(on, c, radius, Rule::kPositive, circle.radius);
    obstacles->push_back(circle);
  }
}

void ReadRobot(const Node& node, const cfg::Robot& r, Scenario* s) {
  if (r.has_kind()) {
    s->planner.robot.kind =
        MapEnum(node, "kind", r.kind(),
                {std::pair{cfg::Robot::SINGLE_INTEGRATOR, RobotKind::kSingleIntegrator},
                 std::pair{cfg::Robot::UNICYCLE, RobotKind::kUnicycle}});
  }
  if (r.has_start()) {
    const Node sn = node.Child(r.start(), "start");
    const cfg::Pose& p = r.start();
    if (!p.has_x()) {
      sn.Fail("x", "must be set");
    }
    if (!p.has_y()) {
      sn.Fail("y", "must be set");
    }
    s->robot_start.x() = CheckDouble(sn, "x", p.x(), Rule::kPosition);
    s->robot_start.y() = CheckDouble(sn, "y", p.y(), Rule::kPosition);
    s->robot_start.z() = p.has_theta() ? CheckDouble(sn, "theta", p.theta(), Rule::kFinite) : 0.0;
  }
  if (r.has_u_max()) {
    s->planner.robot.u_max = ReadVec2(node.Child(r.u_max(), "u_max"), r.u_max(), Rule::kPositive);
  }
}

std::int64_t CheckPositiveInt64(const Node& node, const char* name, std::int64_t value) {
  if (value <= 0) {
    node.Fail(name, "must be > 0, got " + Show(value));
  }
  return value;
}

void ReadModes(const Node& node, const pb::RepeatedPtrField<cfg::Mode>& m,
               std::vector<Mode>* modes);

AgentStart ReadPerson(const Node& node, const cfg::Person& m) {
  if (!m.has_start()) node.Fail("start", "must be set");
  AgentStart person;
  person.position = ReadVec2(node.Child(m.start(), "start"), m.start(), Rule::kPosition);
  if (m.route_size() > kMaxRoutePoints) {
    node.Fail("route", "has " + std::to_string(m.route_size()) + " waypoints, at most " +
                           std::to_string(kMaxRoutePoints));
  }
  for (int i = 0; i < m.route_size(); ++i) {
    person.route.push_back(
        ReadVec2(node.Child(m.route(i), "route", i), m.route(i), Rule::kPosition));
  }
  SP_BOOL(m, loop, person.loop);
  if (person.loop && person.route.empty()) node.Fail("loop", "needs a route");
  if (m.has_speed()) person.speed = CheckDouble(node, "speed", m.speed(), Rule::kNonNegative);
  SP_DOUBLE(node, m, enter_time, Rule::kNonNegative, person.enter_time);
  if (m.has_radius()) person.radius = CheckDouble(node, "radius", m.radius(), Rule::kPositive);
  if (!m.modes().empty()) {
    person.modes.emplace();
    ReadModes(node, m.modes(), &*person.modes);
  }
  return person;
}

void ReadAgents(const Node& node, const cfg::Agents& a, Scenario* s) {
  if (a.start_size() > 0 || a.person_size() > 0) {
    s->agents.clear();
    for (int i = 0; i < a.start_size(); ++i) {
      AgentStart start;
      start.position = ReadVec2(node.Child(a.start(i), "start", i), a.start(i), Rule::kPosition);
      s->agents.push_back(start);
    }
    for (int i = 0; i < a.person_size(); ++i) {
      s->agents.push_back(ReadPerson(node.Child(a.person(i), "person", i), a.person(i)));
    }
  }
  SP_DOUBLE(node, a, belief_variance, Rule::kPositive, s->tracker.belief_variance);
}

void ReadSensor(const Node& node, const cfg::Sensor& m, SensorParams* out) {
  SP_DOUBLE(node, m, position_std, Rule::kNonNegative, out->position_std);
}

void ReadTracker(const Node& node, const cfg::Tracker& m, bool agents_set_belief_variance,
                 TrackerParams* out) {
  if (m.has_kind()) {
    out->kind = MapEnum(node, "kind", m.kind(),
                        {std::pair{cfg::Tracker::DIRECT, TrackerKind::kDirect},
                         std::pair{cfg::Tracker::KALMAN, TrackerKind::kKalman}});
  }
  if (m.has_belief_variance() && agents_set_belief_variance) {
    node.Fail("belief_variance",
              "also set as agents.belief_variance; set one of the two (they are the same value)");
  }
  SP_DOUBLE(node, m, belief_variance, Rule::kPositive, out->belief_variance);
  SP_DOUBLE(node, m, measurement_std, Rule::kPositive, out->measurement_std);
  SP_DOUBLE(node, m, accel_noise_psd, Rule::kPositive, out->accel_noise_psd);
  SP_DOUBLE(node, m, initial_velocity_variance, Rule::kPositive, out->initial_velocity_variance);
  if (m.has_track_timeout_ns()) {
    out->track_timeout_ns = CheckPositiveInt64(node, "track_timeout_ns", m.track_timeout_ns());
  }
  SP_INT_RANGE(node, m, max_agents, 1, kMaxTrackedAgents, out->max_agents);
  SP_DOUBLE(node, m, max_position, Rule::kPositive, out->max_position);
}

Activation ReadActivation(const Node& node, const cfg::Activation& a) {
  Activation out;
  switch (a.kind_case()) {
    case cfg::Activation::kSensingRadius: {
      out.kind = Activation::Kind::kSensingRadius;
      const Node n = node.Child(a.sensing_radius(), "sensing_radius");
      SP_DOUBLE(n, a.sensing_radius(), range, Rule::kPositive, out.range);
      break;
    }
    case cfg::Activation::kFieldOfView: {
      out.kind = Activation::Kind::kFieldOfView;
      const cfg::FieldOfView& f = a.field_of_view();
      const Node n = node.Child(f, "field_of_view");
      SP_DOUBLE(n, f, range, Rule::kPositive, out.range);
      if (f.has_half_angle_deg()) {
        const double deg = CheckDouble(n, "half_angle_deg", f.half_angle_deg(), Rule::kFinite);
        if (!(deg > 0.0 && deg <= 180.0)) {
          n.Fail("half_angle_deg", "must be in (0, 180] degrees, got " + Show(deg));
        }
        out.half_angle = deg * kPi / 180.0;
      }
      break;
    }
    case cfg::Activation::KIND_NOT_SET:
      node.FailHere("must set one of sensing_radius, field_of_view");
  }
  return out;
}

void ReadModes(const Node& node, const pb::RepeatedPtrField<cfg::Mode>& m,
               std::vector<Mode>* modes) {
  if (m.empty()) {
    return;
  }
  std::vector<Mode> out;
  std::set<std::string> names;
  const int last = m.size() - 1;
  for (int i = 0; i <= last; ++i) {
    const cfg::Mode& pm = m.Get(i);
    const Node mn = node.Child(pm, "modes", i);
    Mode mode;
    if (!pm.has_name()) {
      mn.Fail("name", "must be set");
    }
    if (pm.name().empty()) {
      mn.Fail("name", "must not be empty");
    }
    if (!names.insert(pm.name()).second) {
      mn.Fail("name", "duplicate mode name \"" + pm.name() + "\"");
    }
    mode.name = pm.name();
    SP_BOOL(pm, attentive, mode.attentive);
    for (int j = 0; j < pm.activations_size(); ++j) {
      mode.activations.push_back(
          ReadActivation(mn.Child(pm.activations(j), "activations", j), pm.activations(j)));
    }
    if (i < last && mode.activations.empty()) {
      mn.FailHere("mode \"" + mode.name +
                  "\" has no activations but is not the last mode; it would always be active "
                  "and the modes after it unreachable (only the last mode may have no "
                  "activations)");
    }
    if (i == last && !mode.activations.empty()) {
      mn.FailHere("the last mode (\"" + mode.name +
                  "\") must have no activations, so that the modes cover every state");
    }
    out.push_back(std::move(mode));
  }
  *modes = std::move(out);
}

void ReadAgentModel(const Node& node, const cfg::AgentModel& m, AgentModelParams* out) {
  if (m.has_u_nominal()) {
    out->u_nominal = ReadVec2(node.Child(m.u_nominal(), "u_nominal"), m.u_nominal(), Rule::kFinite);
  }
  SP_DOUBLE(node, m, gain, Rule::kNonNegative, out->gain);
  SP_DOUBLE(node, m, influence_radius, Rule::kPositive, out->influence_radius);
  SP_DOUBLE(node, m, u_max, Rule::kPositive, out->u_max);
  if (m.has_noise()) {
    const cfg::Noise& noise = m.noise();
    const Node nn = node.Child(noise, "noise");
    switch (noise.model_case()) {
      case cfg::Noise::kStateDependent: {
        const cfg::StateDependentNoise& sd = noise.state_dependent();
        const Node sn = nn.Child(sd, "state_dependent");
        out->noise = NoiseModel::kStateDependent;
        SP_DOUBLE(sn, sd, alpha, Rule::kNonNegative, out->noise_alpha);
        SP_DOUBLE(sn, sd, beta, Rule::kPositive, out->noise_beta);
        break;
      }
      case cfg::Noise::kConstant: {
        const cfg::ConstantNoise& c = noise.constant();
        out->noise = NoiseModel::kConstant;
        SP_DOUBLE(nn.Child(c, "constant"), c, variance, Rule::kNonNegative,
                  out->noise_constant_variance);
        break;
      }
      case cfg::Noise::MODEL_NOT_SET:
        nn.FailHere("must set one of state_dependent, constant");
    }
  }
  SP_BOOL(m, agent_repulsion, out->agent_repulsion);
  ReadModes(node, m.modes(), &out->modes);
}

void ReadSocialForce(const Node& node, const cfg::SocialForce& m, SocialForceParams* out) {
  SP_DOUBLE(node, m, relaxation_time, Rule::kPositive, out->relaxation_time);
  SP_DOUBLE(node, m, max_speed_factor, Rule::kPositive, out->max_speed_factor);
  SP_DOUBLE(node, m, agent_strength, Rule::kPositive, out->agent_strength);
  SP_DOUBLE(node, m, agent_range, Rule::kPositive, out->agent_range);
  SP_DOUBLE(node, m, obstacle_strength, Rule::kPositive, out->obstacle_strength);
  SP_DOUBLE(node, m, obstacle_range, Rule::kPositive, out->obstacle_range);
}

void ReadMppi(const Node& node, const cfg::Mppi& m, MppiParams* out) {
  SP_INT_RANGE(node, m, samples, 1, kMaxSamples, out->samples);
  SP_INT_RANGE(node, m, horizon, 1, kMaxHorizon, out->horizon);
  const double sample_bytes = 16.0 * out->samples * out->horizon;  // two doubles per step
  if (sample_bytes > kMaxSampleBytes) {
    node.Fail(m.has_samples() ? "samples" : "horizon",
              "samples x horizon = " + Show(static_cast<long long>(out->samples) * out->horizon) +
                  ": the control samples alone would take " +
                  Show(static_cast<long long>(sample_bytes / (1 << 20))) + " MiB, more than 4 GiB");
  }
  SP_DOUBLE(node, m, noise_variance, Rule::kPositive, out->noise_variance);
  SP_BOOL(m, clip_noise, out->clip_noise);
  SP_DOUBLE(node, m, noise_clip, Rule::kPositive, out->noise_clip);
  SP_DOUBLE(node, m, lambda, Rule::kPositive, out->lambda);
  SP_BOOL(m, normalize_costs, out->normalize_costs);
  SP_DOUBLE(node, m, target_ess, Rule::kNonNegative, out->target_ess);
  if (out->target_ess >= 1.0) {
    node.Fail("target_ess",
              "must be < 1 (a fraction of the samples), got " + Show(out->target_ess));
  }
  if (m.has_initial_control()) {
    out->initial_control = ReadVec2(node.Child(m.initial_control(), "initial_control"),
                                    m.initial_control(), Rule::kFinite);
  }
  if (m.has_seed()) {
    out->seed = m.seed();
  }
  SP_INT_RANGE(node, m, threads, 0, kMaxThreads, out->threads);
  SP_DOUBLE(node, m, noise_correlation, Rule::kNonNegative, out->noise_correlation);
  if (out->noise_correlation >= 1.0) {
    node.Fail("noise_correlation", "must be < 1 (1 would never change a sample's noise), got " +
                                       Show(out->noise_correlation));
  }
  if (m.has_precision()) {
    out->precision = MapEnum(node, "precision", m.precision(),
                             {std::pair{cfg::Mppi::DOUBLE, RolloutPrecision::kDouble},
                              std::pair{cfg::Mppi::FLOAT, RolloutPrecision::kFloat}});
  }
}

void ReadCost(const Node& node, const cfg::Cost& c, double dt, CostParams* out) {
  SP_DOUBLE(node, c, goal_weight, Rule::kNonNegative, out->goal_weight);
  SP_DOUBLE(node, c, agent_weight, Rule::kNonNegative, out->agent_weight);
  SP_DOUBLE(node, c, obstacle_weight, Rule::kNonNegative, out->obstacle_weight);
  SP_DOUBLE(node, c, risk_alpha, Rule::kNonNegative, out->risk_alpha);
  if (c.has_risk_form()) {
    out->risk_form = MapEnum(
        node, "risk_form", c.risk_form(),
        {std::pair{cfg::Cost::MIN, RiskForm::kMin}, std::pair{cfg::Cost::SUM, RiskForm::kSum}});
  }
  SP_DOUBLE(node, c, robot_radius, Rule::kNonNegative, out->robot_radius);
  SP_DOUBLE(node, c, agent_radius, Rule::kNonNegative, out->agent_radius);
  SP_DOUBLE(node, c, barrier_floor, Rule::kPositive, out->barrier_floor);
  SP_DOUBLE(node, c, barrier_range, Rule::kPositive, out->barrier_range);
  SP_BOOL(c, obstacle_center_distance, out->obstacle_center_distance);
  SP_DOUBLE(node, c, control_weight, Rule::kNonNegative, out->control_weight);
  SP_DOUBLE(node, c, risk_discount, Rule::kPositive, out->risk_discount);
  if (out->risk_discount > 1.0) {
    node.Fail("risk_discount", "must be <= 1, got " + Show(out->risk_discount));
  }
  SP_BOOL(c, linear_goal, out->linear_goal);
  SP_DOUBLE(node, c, obstruction_weight, Rule::kNonNegative, out->obstruction_weight);
  if (c.has_geodesic_goal()) {
    const Node gn = node.Child(c.geodesic_goal(), "geodesic_goal");
    const cfg::GeodesicGoal& g = c.geodesic_goal();
    out->geodesic_goal = true;
    SP_DOUBLE(gn, g, resolution, Rule::kPositive, out->geodesic_resolution);
    SP_DOUBLE(gn, g, clearance, Rule::kNonNegative, out->geodesic_clearance);
  }
  if (c.has_standoff()) {
    const Node sn = node.Child(c.standoff(), "standoff");
    const cfg::Standoff& so = c.standoff();
    out->standoff.time = 1.0;  // present: on, with its own default
    SP_DOUBLE(sn, so, time, Rule::kPositive, out->standoff.time);
    if (out->standoff.time > kMaxStandoffSteps * dt) {
      sn.Fail("time", "must be at most 100000 dt (" + Show(kMaxStandoffSteps * dt) + " s), got " +
                          Show(out->standoff.time));
    }
    SP_DOUBLE(sn, so, distance, Rule::kPositive, out->standoff.distance);
    SP_DOUBLE(sn, so, obstruction_gain, Rule::kFinite, out->standoff.obstruction_gain);
    if (out->standoff.obstruction_gain < 1.0) {
      sn.Fail("obstruction_gain", "must be >= 1, got " + Show(out->standoff.obstruction_gain));
    }
    SP_DOUBLE(sn, so, held_back, Rule::kPositive, out->standoff.held_back);
    if (out->standoff.held_back > 1.0) {
      sn.Fail("held_back", "must be <= 1, got " + Show(out->standoff.held_back));
    }
  }
}

void ReadPrediction(const Node& node, const cfg::Prediction& p, PredictionConfig* out) {
  if (p.has_variant() && !ParseVariantName(p.variant(), out)) {
    node.Fail("variant", "unknown variant \"" + p.variant() +
                             "\"; expected ecut-aware, ecut-mean, ecut-unaware, "
                             "const-velocity or mc-K (K an integer, 1 <= K <= " +
                             std::to_string(kMaxMonteCarloParticles) + ")");
  }
  if (p.has_ut()) {
    const cfg::Ut& ut = p.ut();
    const Node un = node.Child(ut, "ut");
    SP_DOUBLE(un, ut, alpha, Rule::kPositive, out->ut.alpha);
    SP_DOUBLE(un, ut, beta, Rule::kFinite, out->ut.beta);
    SP_DOUBLE(un, ut, kappa, Rule::kFinite, out->ut.kappa);
    // n + lambda = alpha² (n + kappa) must be > 0 (sqrt of it scales the points).
    constexpr double kStateDim = 2.0;
    const double spread = out->ut.alpha * out->ut.alpha * (kStateDim + out->ut.kappa);
    if (!(spread > 0.0)) {
      un.Fail(ut.has_kappa() ? "kappa" : "alpha",
              "alpha^2 * (n + kappa) must be > 0 with n = 2, got " + Show(spread));
    }
  }
  SP_BOOL(p, diagonal_covariance, out->diagonal_covariance);
  SP_DOUBLE(node, p, cv_variance_per_step, Rule::kNonNegative, out->cv_variance_per_step);
  SP_BOOL(p, nominal_from_belief, out->nominal_from_belief);
  SP_INT_RANGE(node, p, max_predicted, 0, kMaxTrackedAgents, out->max_predicted);
}

void ReadPathFollowing(const Node& node, const cfg::PathFollowing& m, PathFollowingParams* out) {
  out->enabled = true;
  SP_DOUBLE(node, m, weight, Rule::kNonNegative, out->weight);
  SP_DOUBLE(node, m, lookahead, Rule::kPositive, out->lookahead);
  SP_INT_RANGE(node, m, local_points, 2, kMaxLocalPathPoints, out->local_points);
  SP_DOUBLE(node, m, resolution, Rule::kPositive, out->resolution);
  SP_DOUBLE(node, m, clearance, Rule::kNonNegative, out->clearance);
}

Scenario Convert(const Node& root, const cfg::Scenario& m, const std::string& source_name) {
  Scenario s;
  if (m.has_name()) {
    s.name = m.name();
  }
  SP_DOUBLE(root, m, dt, Rule::kPositive, s.dt);
  s.planner.mppi.dt = s.dt;  // one step for simulation and planning
  SP_INT(root, m, episode_steps, 1, s.episode_steps);
  if (m.has_goal()) {
    s.planner.cost.goal = ReadVec2(root.Child(m.goal(), "goal"), m.goal(), Rule::kPosition);
  }
  SP_DOUBLE(root, m, goal_tolerance, Rule::kPositive, s.goal_checker.xy_tolerance);
  SP_DOUBLE(root, m, goal_yaw_tolerance, Rule::kPositive, s.goal_checker.yaw_tolerance);
  if (s.goal_checker.yaw_tolerance > M_PI) {
    root.Fail("goal_yaw_tolerance", "must be <= pi, got " + Show(s.goal_checker.yaw_tolerance));
  }
  SP_DOUBLE(root, m, goal_give_way_time, Rule::kNonNegative, s.goal_checker.give_way_time);
  SP_DOUBLE(root, m, goal_give_way_margin, Rule::kNonNegative, s.goal_checker.give_way_margin);
  if (m.has_world()) {
    ReadWorld(root.Child(m.world(), "world"), m.world(), source_name, &s);
  }
  if (m.has_robot()) {
    ReadRobot(root.Child(m.robot(), "robot"), m.robot(), &s);
  }
  if (m.has_agents()) {
    ReadAgents(root.Child(m.agents(), "agents"), m.agents(), &s);
  }
  if (m.has_predictor_model()) {
    ReadAgentModel(root.Child(m.predictor_model(), "predictor_model"), m.predictor_model(),
                   &s.predictor_model);
  }
  if (m.has_truth_model()) {
    ReadAgentModel(root.Child(m.truth_model(), "truth_model"), m.truth_model(), &s.truth.model);
  }
  if (m.has_truth_social_force()) {
    s.truth.social_force = true;
    ReadSocialForce(root.Child(m.truth_social_force(), "truth_social_force"),
                    m.truth_social_force(), &s.truth.force);
  }
  if (m.has_sensor()) {
    ReadSensor(root.Child(m.sensor(), "sensor"), m.sensor(), &s.sensor);
  }
  if (m.has_tracker()) {
    ReadTracker(root.Child(m.tracker(), "tracker"), m.tracker(),
                m.has_agents() && m.agents().has_belief_variance(), &s.tracker);
  }
  if (m.has_mppi()) {
    ReadMppi(root.Child(m.mppi(), "mppi"), m.mppi(), &s.planner.mppi);
  }
  if (m.has_cost()) {
    ReadCost(root.Child(m.cost(), "cost"), m.cost(), s.planner.mppi.dt, &s.planner.cost);
  }
  if (m.has_prediction()) {
    ReadPrediction(root.Child(m.prediction(), "prediction"), m.prediction(), &s.planner.prediction);
  }
  if (m.has_path_following()) {
    ReadPathFollowing(root.Child(m.path_following(), "path_following"), m.path_following(),
                      &s.planner.path_following);
  }
  return s;
}

#undef SP_DOUBLE
#undef SP_INT
#undef SP_BOOL

}  // namespace

Scenario ParseScenarioText(const std::string& text, const std::string& source_name,
                           std::optional<std::uint64_t> instance_seed) {
  cfg::Scenario message;
  ParseInfoTree tree;
  TextFormatErrors errors(&text, source_name);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &message)) {
    throw ConfigError(errors.empty() ? source_name + ": cannot parse scenario" : errors.Joined());
  }
  // The drawn instance keeps the file's entries at their indices, so the
  // parse info still places them; the drawn ones have none (and are valid).
  if (IsScenarioFamily(message)) {
    message = DrawScenarioInstance(message, &tree, source_name, instance_seed);
  }
  const Node root(&source_name, &message, &tree, "", ParseLocation(0, 0));
  return Convert(root, message, source_name);
}

namespace {

/// The text of a configuration file `what` ("scenario", "robot file"),
/// refused when it cannot be read or sets nothing.
std::string ReadConfigText(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": cannot open file: is a directory");
  }
  errno = 0;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path + ": cannot open file" +
                      (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::string text;
  char chunk[4096];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    throw ConfigError(path + ": cannot read file");
  }
  // A file that sets nothing would run the built-in defaults unnoticed.
  std::istringstream lines(text);
  bool empty = true;
  for (std::string line; empty && std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    empty = first == std::string::npos || line[first] == '#';
  }
  if (empty) throw ConfigError(path + ": the " + what + " is empty (only blanks and comments)");
  return text;
}

}  // namespace

std::string ReadScenarioText(const std::string& path) { return ReadConfigText(path, "scenario"); }

Scenario LoadScenarioFile(const std::string& path) {
  return ParseScenarioText(ReadScenarioText(path), path);
}

Scenario ParseRobotText(const std::string& text, const std::string& source_name) {
  // The robot's fields are the scenario's, so the text is checked against
  // RobotConfig (a simulation field is an unknown field there) and then
  // read as a scenario, with every range check and position of one.
  cfg::RobotConfig message;
  TextFormatErrors errors(&text, source_name);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &message)) {
    throw ConfigError(
        (errors.empty() ? source_name + ": cannot parse the robot file" : errors.Joined()) +
        " (a robot file holds only name, dt, goal_tolerance, goal_yaw_tolerance, "
        "goal_give_way_time, goal_give_way_margin, "
        "world, robot, predictor_model, mppi, cost, prediction, tracker and path_following: "
        "docs/ROBOT.md)");
  }
  return ParseScenarioText(text, source_name);
}

Scenario LoadRobotFile(const std::string& path) {
  return ParseRobotText(ReadConfigText(path, "robot file"), path);
}

}  // namespace sigmaplan
