#include "services/config/scenario_family.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "services/config/config_node.h"
#include "services/config/scenario_config.h"
#include "services/config/text_format_errors.h"

namespace sigmaplan {
namespace {

namespace pb = google::protobuf;
namespace cfg = sigmaplan::config;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;
using ParseLocation = pb::TextFormat::ParseLocation;

/// [m] Crowd.spacing and RandomObstacles.clearance when the file sets none
/// (families.py's crowds keep 0.7 m, its obstacles 1 m from start and goal).
constexpr double kDefaultSpacing = 0.7;
constexpr double kDefaultClearance = 1.0;
constexpr char kInattentiveMode[] = "inattentive";

using config_detail::Node;
using config_detail::Show;

// --- the generator -------------------------------------------------------------

/// Uniform draws from std::mt19937_64, by mappings of its 64-bit words that
/// give the same numbers on every platform.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}

  /// In [0, 1): the top 53 bits, exactly representable.
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// In [lo, hi] (lo when lo == hi).
  double Uniform(double lo, double hi) { return std::min(hi, lo + (hi - lo) * Unit()); }

  /// In [lo, hi], each equally likely: words above the largest multiple of
  /// the span are drawn again (modulo alone would favour the small values).
  int Integer(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                std::numeric_limits<std::uint64_t>::max() % span;
    std::uint64_t word = engine_();
    while (word >= limit) word = engine_();
    return lo + static_cast<int>(word % span);
  }

  bool Bernoulli(double p) { return Unit() < p; }

 private:
  std::mt19937_64 engine_;
};

// --- checking the groups -----------------------------------------------------------

struct Interval {
  double lo{0.0};
  double hi{0.0};
};

struct Rect {
  double x_min{0.0}, x_max{0.0}, y_min{0.0}, y_max{0.0};
};

double Finite(const Node& place, const char* name, double value) {
  if (!std::isfinite(value)) place.Fail(name, "must be finite, got " + Show(value));
  return value;
}

/// A coordinate [m]: finite and within kMaxPosition of the origin, as a
/// scenario's positions.
double Coordinate(const Node& place, const char* name, double value) {
  Finite(place, name, value);
  if (std::abs(value) > config_detail::kMaxPosition) {
    place.Fail(name, "must be within 1e6 m of the origin, got " + Show(value));
  }
  return value;
}

/// Box `name` of `parent`; `area`: min < max on both axes (a region to draw in).
Rect ReadBox(const Node& parent, const char* name, const cfg::Box& b, bool area) {
  const Node place = parent.Child(b, name);
  if (!b.has_x_min()) place.Fail("x_min", "must be set");
  if (!b.has_x_max()) place.Fail("x_max", "must be set");
  if (!b.has_y_min()) place.Fail("y_min", "must be set");
  if (!b.has_y_max()) place.Fail("y_max", "must be set");
  const Rect r{Coordinate(place, "x_min", b.x_min()), Coordinate(place, "x_max", b.x_max()),
               Coordinate(place, "y_min", b.y_min()), Coordinate(place, "y_max", b.y_max())};
  const char* relation = area ? "<" : "<=";
  if (area ? !(r.x_min < r.x_max) : !(r.x_min <= r.x_max)) {
    place.Fail("x_max", std::string("must be > x_min") + (area ? "" : " or equal to it") +
                            " (x_min " + relation + " x_max), got x_min " + Show(r.x_min) +
                            ", x_max " + Show(r.x_max) + (area ? ": the region is empty" : ""));
  }
  if (area ? !(r.y_min < r.y_max) : !(r.y_min <= r.y_max)) {
    place.Fail("y_max", std::string("must be > y_min") + (area ? "" : " or equal to it") +
                            " (y_min " + relation + " y_max), got y_min " + Show(r.y_min) +
                            ", y_max " + Show(r.y_max) + (area ? ": the region is empty" : ""));
  }
  return r;
}

enum class Bound { kNonNegative, kPositive };

Interval ReadRange(const Node& parent, const char* name, const cfg::Range& m, Bound bound) {
  const Node place = parent.Child(m, name);
  if (!m.has_min()) place.Fail("min", "must be set");
  if (!m.has_max()) place.Fail("max", "must be set");
  const Interval r{Finite(place, "min", m.min()), Finite(place, "max", m.max())};
  if (bound == Bound::kPositive && !(r.lo > 0.0)) {
    place.Fail("min", "must be > 0, got " + Show(r.lo));
  }
  if (bound == Bound::kNonNegative && !(r.lo >= 0.0)) {
    place.Fail("min", "must be >= 0, got " + Show(r.lo));
  }
  if (r.hi < r.lo) {
    place.Fail("max", "must be >= min (" + Show(r.lo) + "), got " + Show(r.hi));
  }
  return r;
}

struct Count {
  int lo{0};
  int hi{0};
};

Count ReadCount(const Node& parent, const cfg::CountRange* m, int limit, const char* what) {
  if (m == nullptr) parent.Fail("count", "must be set");
  const Node place = parent.Child(*m, "count");
  if (!m->has_min()) place.Fail("min", "must be set");
  if (!m->has_max()) place.Fail("max", "must be set");
  if (m->min() < 0) place.Fail("min", "must be >= 0, got " + Show(m->min()));
  if (m->max() < m->min()) {
    place.Fail("max", "must be >= min (" + Show(m->min()) + "), got " + Show(m->max()));
  }
  if (m->max() > limit) {
    place.Fail("max",
               std::string("must be <= ") + Show(limit) + " (" + what + "), got " + Show(m->max()));
  }
  return {m->min(), m->max()};
}

struct ObstacleGroup {
  Node place;
  Count count;
  Rect region;
  Interval radius;
  double clearance{kDefaultClearance};
};

struct CrowdGroup {
  Node place;
  Count count;
  Rect region;
  double spacing{kDefaultSpacing};
  std::optional<Interval> speed;
  std::optional<Rect> destination;
  std::optional<Interval> radius;
  double inattentive{0.0};
  std::optional<Interval> enter_time;
};

double NonNegative(const Node& place, const char* name, double value) {
  Finite(place, name, value);
  if (!(value >= 0.0)) place.Fail(name, "must be >= 0, got " + Show(value));
  return value;
}

// --- geometry ------------------------------------------------------------------------

/// Distance from p to the segment ab.
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// A wall of the file, for the people's clearance from it.
struct WallShape {
  std::vector<Eigen::Vector2d> points;
  bool closed{false};
  double half_thickness{0.0};

  /// Distance from p to the wall's surface; 0 inside a closed one.
  double Distance(const Eigen::Vector2d& p) const {
    double d = std::numeric_limits<double>::infinity();
    const std::size_t n = points.size();
    const std::size_t segments = closed ? n : n - 1;
    bool inside = false;
    for (std::size_t i = 0; i < segments; ++i) {
      const Eigen::Vector2d& a = points[i];
      const Eigen::Vector2d& b = points[(i + 1) % n];
      d = std::min(d, SegmentDistance(p, a, b));
      if (closed && ((a.y() > p.y()) != (b.y() > p.y())) &&
          p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
        inside = !inside;
      }
    }
    return inside ? 0.0 : std::max(0.0, d - half_thickness);
  }
};

/// A point the file sets (robot start, goal), or the struct default; none
/// when a value is not finite (the loader refuses it with its place).
template <typename XY>
std::optional<Eigen::Vector2d> Point(bool set, const XY& v, const Eigen::Vector2d& fallback) {
  if (!set) return fallback;
  const Eigen::Vector2d p(v.x(), v.y());
  if (!p.allFinite()) return std::nullopt;
  return p;
}

cfg::Vec2 ToVec2(const Eigen::Vector2d& p) {
  cfg::Vec2 v;
  v.set_x(p.x());
  v.set_y(p.y());
  return v;
}

}  // namespace

bool IsScenarioFamily(const cfg::Scenario& m) {
  return m.world().random_obstacles_size() > 0 || m.agents().crowd_size() > 0;
}

cfg::Scenario DrawScenarioInstance(const cfg::Scenario& family, const ParseInfoTree* tree,
                                   const std::string& source_name,
                                   std::optional<std::uint64_t> seed) {
  const Node root(&source_name, &family, tree, "", ParseLocation(0, 0));
  const Node world = root.Child(family.world(), "world");
  const Node agents = root.Child(family.agents(), "agents");
  if (!seed.has_value()) {
    const Node first = family.world().random_obstacles_size() > 0
                            ? world.Child(family.world().random_obstacles(0), "random_obstacles", 0)
                            : agents.Child(family.agents().crowd(0), "crowd", 0);
    first.FailHere(
        "this scenario is a family (crowd or random_obstacles groups), drawn per seed by "
        "sigmaplan-episode and sigmaplan-eval only; draw an instance with sigmaplan-episode "
        "--seed S --write-instance FILE and run that file");
  }

  // Every group is checked before anything is drawn, so that an error does
  // not depend on the seed.
  std::vector<ObstacleGroup> obstacle_groups;
  long long most_obstacles = family.world().obstacles_size();
  for (int i = 0; i < family.world().random_obstacles_size(); ++i) {
    const cfg::RandomObstacles& m = family.world().random_obstacles(i);
    const Node place = world.Child(m, "random_obstacles", i);
    ObstacleGroup g{place, {}, {}, {}, kDefaultClearance};
    g.count = ReadCount(place, m.has_count() ? &m.count() : nullptr, kMaxFamilyObstacles,
                        "obstacles of an instance");
    if (!m.has_region()) place.Fail("region", "must be set");
    g.region = ReadBox(place, "region", m.region(), true);
    if (!m.has_radius()) place.Fail("radius", "must be set");
    g.radius = ReadRange(place, "radius", m.radius(), Bound::kPositive);
    if (m.has_clearance()) g.clearance = NonNegative(place, "clearance", m.clearance());
    most_obstacles += g.count.hi;
    if (most_obstacles > kMaxFamilyObstacles) {
      place.Fail("count", "the file's obstacles and the groups' count.max add up to " +
                              Show(most_obstacles) + ", more than " + Show(kMaxFamilyObstacles));
    }
    obstacle_groups.push_back(g);
  }
  std::vector<CrowdGroup> crowds;
  long long most_people = family.agents().start_size() + family.agents().person_size();
  for (int i = 0; i < family.agents().crowd_size(); ++i) {
    const cfg::Crowd& m = family.agents().crowd(i);
    const Node place = agents.Child(m, "crowd", i);
    CrowdGroup g{place, {}, {}, kDefaultSpacing, {}, {}, {}, 0.0, {}};
    g.count = ReadCount(place, m.has_count() ? &m.count() : nullptr, kMaxFamilyPeople,
                        "people of an instance");
    if (!m.has_region()) place.Fail("region", "must be set");
    g.region = ReadBox(place, "region", m.region(), true);
    if (m.has_spacing()) g.spacing = NonNegative(place, "spacing", m.spacing());
    if (m.has_speed()) g.speed = ReadRange(place, "speed", m.speed(), Bound::kNonNegative);
    if (m.has_destination()) g.destination = ReadBox(place, "destination", m.destination(), false);
    if (m.has_radius()) g.radius = ReadRange(place, "radius", m.radius(), Bound::kPositive);
    if (m.has_inattentive_fraction()) {
      g.inattentive = Finite(place, "inattentive_fraction", m.inattentive_fraction());
      if (!(g.inattentive >= 0.0 && g.inattentive <= 1.0)) {
        place.Fail("inattentive_fraction", "must be in [0, 1], got " + Show(g.inattentive));
      }
    }
    if (m.has_enter_time()) {
      g.enter_time = ReadRange(place, "enter_time", m.enter_time(), Bound::kNonNegative);
    }
    most_people += g.count.hi;
    if (most_people > kMaxFamilyPeople) {
      place.Fail("count", "the file's people and the groups' count.max add up to " +
                              Show(most_people) + ", more than " + Show(kMaxFamilyPeople));
    }
    crowds.push_back(g);
  }

  const Scenario defaults;
  const std::optional<Eigen::Vector2d> start =
      Point(family.robot().has_start(), family.robot().start(), defaults.robot_start.head<2>());
  const std::optional<Eigen::Vector2d> goal =
      Point(family.has_goal(), family.goal(), defaults.planner.cost.goal);
  // Distance from p to the robot's start and the goal (infinite for one the
  // loader will refuse).
  auto task_distance = [&](const Eigen::Vector2d& p) {
    double d = std::numeric_limits<double>::infinity();
    if (start) d = std::min(d, (p - *start).norm());
    if (goal) d = std::min(d, (p - *goal).norm());
    return d;
  };

  cfg::Scenario out = family;
  cfg::World* out_world = out.mutable_world();
  out_world->clear_random_obstacles();
  cfg::Agents* out_agents = out.mutable_agents();
  out_agents->clear_crowd();
  Draws draws(*seed);

  for (const ObstacleGroup& g : obstacle_groups) {
    const int count = draws.Integer(g.count.lo, g.count.hi);
    for (int k = 0; k < count; ++k) {
      bool placed = false;
      for (int attempt = 0; attempt < kPlacementTries && !placed; ++attempt) {
        const Eigen::Vector2d c(draws.Uniform(g.region.x_min, g.region.x_max),
                                draws.Uniform(g.region.y_min, g.region.y_max));
        const double r = draws.Uniform(g.radius.lo, g.radius.hi);
        if (task_distance(c) < r + g.clearance) continue;
        cfg::Circle* circle = out_world->add_obstacles();
        *circle->mutable_center() = ToVec2(c);
        circle->set_radius(r);
        placed = true;
      }
      if (!placed) {
        g.place.FailHere("placed " + Show(k) + " of " + Show(count) + " obstacles (seed " +
                         Show(*seed) + "): " + Show(kPlacementTries) +
                         " draws of the next came within its radius + clearance (" +
                         Show(g.clearance) +
                         " m) of the robot's start or the goal; enlarge the region or lower "
                         "the radius or clearance");
      }
    }
  }

  // What the people keep clear of: obstacles (with the default radius where
  // the file sets none), walls and the people placed before.
  std::vector<std::pair<Eigen::Vector2d, double>> obstacles;
  for (const cfg::Circle& c : out_world->obstacles()) {
    if (!c.has_center()) continue;  // refused by the loader
    obstacles.emplace_back(Eigen::Vector2d(c.center().x(), c.center().y()),
                           c.has_radius() ? c.radius() : Circle{}.radius);
  }
  std::vector<WallShape> walls;
  for (const cfg::Wall& w : family.world().walls()) {
    WallShape shape;
    for (const cfg::Vec2& p : w.points()) shape.points.emplace_back(p.x(), p.y());
    if (shape.points.size() < (w.closed() ? 3u : 2u)) continue;  // refused by the loader
    shape.closed = w.closed();
    shape.half_thickness = 0.5 * w.thickness();
    walls.push_back(std::move(shape));
  }
  std::vector<Eigen::Vector2d> people;
  for (const cfg::Vec2& p : family.agents().start()) people.emplace_back(p.x(), p.y());
  for (const cfg::Person& p : family.agents().person()) {
    people.emplace_back(p.start().x(), p.start().y());
  }

  for (const CrowdGroup& g : crowds) {
    const int count = draws.Integer(g.count.lo, g.count.hi);
    const double s = g.spacing;
    auto clear = [&](const Eigen::Vector2d& p) {
      if (task_distance(p) < s) return false;
      for (const Eigen::Vector2d& q : people) {
        if ((p - q).norm() < s) return false;
      }
      for (const auto& [c, r] : obstacles) {
        if ((p - c).norm() < r + s) return false;
      }
      for (const WallShape& w : walls) {
        if (w.Distance(p) < s) return false;
      }
      return true;
    };
    for (int k = 0; k < count; ++k) {
      std::optional<Eigen::Vector2d> at;
      for (int attempt = 0; attempt < kPlacementTries && !at; ++attempt) {
        const Eigen::Vector2d p(draws.Uniform(g.region.x_min, g.region.x_max),
                                draws.Uniform(g.region.y_min, g.region.y_max));
        if (clear(p)) at = p;
      }
      if (!at) {
        g.place.FailHere("placed " + Show(k) + " of " + Show(count) + " people (seed " +
                         Show(*seed) + "): " + Show(kPlacementTries) +
                         " draws of the next fell within spacing (" + Show(s) +
                         " m) of a person, an obstacle, a wall, the robot's start or the goal; "
                         "lower count or spacing, or enlarge the region");
      }
      people.push_back(*at);
      cfg::Person* person = out_agents->add_person();
      *person->mutable_start() = ToVec2(*at);
      // Each attribute draws only when the group sets it: a group's people
      // are the same whatever its unset fields.
      if (g.speed) person->set_speed(draws.Uniform(g.speed->lo, g.speed->hi));
      if (g.destination) {
        *person->add_route() =
            ToVec2(Eigen::Vector2d(draws.Uniform(g.destination->x_min, g.destination->x_max),
                                   draws.Uniform(g.destination->y_min, g.destination->y_max)));
      }
      if (g.radius) person->set_radius(draws.Uniform(g.radius->lo, g.radius->hi));
      if (g.inattentive > 0.0 && draws.Bernoulli(g.inattentive)) {
        cfg::Mode* mode = person->add_modes();
        mode->set_name(kInattentiveMode);
        mode->set_attentive(false);
      }
      if (g.enter_time) {
        const double t = draws.Uniform(g.enter_time->lo, g.enter_time->hi);
        if (t > 0.0) person->set_enter_time(t);
      }
    }
  }
  return out;
}

// --- ScenarioFile ----------------------------------------------------------------------

ScenarioFile::ScenarioFile(std::string path) : path_(std::move(path)) {
  text_ = ReadScenarioText(path_);
  cfg::Scenario message;
  TextFormatErrors errors(&text_, path_);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text_, &message)) {
    throw ConfigError(errors.empty() ? path_ + ": cannot parse scenario" : errors.Joined());
  }
  family_ = IsScenarioFamily(message);
  family_name_ = message.has_name() && !message.name().empty()
                     ? message.name()
                     : std::filesystem::path(path_).stem().string();
}

Scenario ScenarioFile::Load(std::uint64_t seed) const {
  return ParseScenarioText(text_, path_,
                           family_ ? std::optional<std::uint64_t>(seed) : std::nullopt);
}

std::string ScenarioFile::InstanceText(std::uint64_t seed) const {
  if (!family_) throw std::logic_error("ScenarioFile::InstanceText: " + path_ + " is no family");
  cfg::Scenario message;
  ParseInfoTree tree;
  TextFormatErrors errors(&text_, path_);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text_, &message)) {
    throw ConfigError(errors.empty() ? path_ + ": cannot parse scenario" : errors.Joined());
  }
  cfg::Scenario instance = DrawScenarioInstance(message, &tree, path_, seed);
  if (instance.world().has_map() && !instance.world().map().empty() &&
      std::filesystem::path(instance.world().map()).is_relative()) {
    instance.mutable_world()->set_map(
        std::filesystem::absolute(std::filesystem::path(path_).parent_path() /
                                  instance.world().map())
            .lexically_normal()
            .string());
  }
  std::string body;
  pb::TextFormat::Printer printer;
  if (!printer.PrintToString(instance, &body)) {
    throw ConfigError(path_ + ": cannot print instance " + Show(seed));
  }
  return "# Instance of the scenario family " + family_name_ + " (" + path_ + "), seed " +
         Show(seed) +
         ":\n# drawn by sigmaplan (services/config/scenario_family.h); draw it "
         "again rather than edit it.\n" +
         body;
}

std::string ScenarioFile::InstanceLabel(std::uint64_t seed) const {
  return "family " + family_name_ + ", seed " + Show(seed);
}

}  // namespace sigmaplan
