// The map on `map`: what the planner and its workers refuse, when two maps
// are the same, the parameter hash of a map, and the walls of a map from the
// topic against the scenario loader's of the same map file (the hospital).
#include "services/nodes/map_topic.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "services/config/map_file.h"
#include "services/config/scenario_config.h"

namespace sigmaplan::nodes {
namespace {

const std::string kDeployDir = SIGMAPLAN_DEPLOY_CONFIG_DIR;
constexpr double kFar = 1e6;

msgs::OccupancyGrid SmallMap() {
  msgs::OccupancyGrid m;
  m.header = {5, "map"};
  m.resolution = 0.05f;
  m.width = 3;
  m.height = 2;
  m.origin = {-1.0, 2.0, 0.0};
  m.data = {0, 100, -1, 50, 0, 100};
  return m;
}

/// The counter CheckMap refuses `m` under; "" if it accepts it.
std::string Refusal(const msgs::OccupancyGrid& m) {
  const std::optional<MapRejection> r = CheckMap(m, "map", kFar);
  return r ? r->counter : "";
}

TEST(MapTopic, ChecksFrameShapeAndValues) {
  EXPECT_EQ(Refusal(SmallMap()), "");
  msgs::OccupancyGrid m = SmallMap();
  m.header.frame_id = "odom";
  EXPECT_EQ(Refusal(m), "rejected_map_frame");
  EXPECT_EQ(CheckMap(m, "map", kFar)->what, "map in frame 'odom', expected 'map'");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (float r : {0.0f, -0.05f, nan, inf}) {
    m = SmallMap();
    m.resolution = r;
    EXPECT_EQ(Refusal(m), "rejected_map_malformed") << r;
  }
  for (double v : {static_cast<double>(nan), static_cast<double>(inf)}) {
    m = SmallMap();
    m.origin.x = v;
    EXPECT_EQ(Refusal(m), "rejected_map_malformed");
    m = SmallMap();
    m.origin.yaw = v;
    EXPECT_EQ(Refusal(m), "rejected_map_malformed");
  }
  m = SmallMap();
  m.origin.x = 1e6 - 0.1;  // its 0.15 m of cells reach beyond 1e6 m
  EXPECT_EQ(Refusal(m), "rejected_map_malformed");
  m = SmallMap();
  m.origin.yaw = 0.1;
  EXPECT_EQ(Refusal(m), "rejected_map_rotated");
  for (std::int8_t v : {std::int8_t{-2}, std::int8_t{101}, std::int8_t{-128}}) {
    m = SmallMap();
    m.data[4] = v;
    EXPECT_EQ(Refusal(m), "rejected_map_malformed") << int{v};
    EXPECT_NE(CheckMap(m, "map", kFar)->what.find("map cell 4 is " + std::to_string(v)),
              std::string::npos);
  }
  // Fewer than 2 x 2 cells (DistanceField's least), more than the ceiling
  // (the cells are not looked at: the count alone is refused).
  m = SmallMap();
  m.width = 6;
  m.height = 1;
  EXPECT_EQ(Refusal(m), "rejected_map_malformed");
  m.width = 4097;
  m.height = 4096;
  m.data.clear();
  EXPECT_EQ(Refusal(m), "rejected_map_malformed");
}

TEST(MapTopic, SameMapAndItsHash) {
  const msgs::OccupancyGrid a = SmallMap();
  msgs::OccupancyGrid b = a;
  b.header = {99, "map"};  // stamp and load time do not count
  b.map_load_time_ns = 123;
  EXPECT_TRUE(SameMap(a, b));
  EXPECT_EQ(MapParamsHash(7, a), MapParamsHash(7, b));
  EXPECT_NE(MapParamsHash(7, a), MapParamsHash(8, a));  // other parameters
  EXPECT_NE(MapParamsHash(7, a), 7u);                   // not the hash without a map
  auto differs = [&](const msgs::OccupancyGrid& c) {
    EXPECT_FALSE(SameMap(a, c));
    EXPECT_NE(MapParamsHash(7, a), MapParamsHash(7, c));
  };
  b = a;
  b.data[5] = 99;
  differs(b);
  b = a;
  b.resolution = 0.1f;
  differs(b);
  b = a;
  b.origin.y = 2.05;
  differs(b);
  b = a;
  b.width = 2;
  b.height = 3;
  differs(b);
}

TEST(MapTopic, MessageOfAGridAndBack) {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.origin = {-12.5, -33.6};
  g.width = 3;
  g.height = 2;
  g.cells = {0, 100, -1, 0, 0, 100};
  const msgs::OccupancyGrid m = MapMessage(g, {4, "world"}, 3);
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.map_load_time_ns, 3);
  EXPECT_EQ(m.resolution, 0.05f);
  const OccupancyGrid back = GridOf(m);
  EXPECT_EQ(back.resolution, 0.05);  // the decimal of the float, not 0.0500000007
  EXPECT_EQ(back.origin, g.origin);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.cells, g.cells);
}

// The hospital map as a map server sends it (its YAML read, resolution as
// float32), a wall of the scenario drawn in: the same distance field, to
// the bit, as the scenario loader's of the map file. Times the rebuild.
TEST(MapTopic, WallsOfAMapAreTheFileLoadersOfTheSameMap) {
  const std::string world =
      "world { map: \"hospital/map.yaml\" walls { points { x: 0 y: 1 } points { x: 2 y: 1 } "
      "thickness: 0.2 } }";
  const Scenario s = ParseScenarioText(world, kDeployDir + "/x.pbtxt");
  ASSERT_NE(s.planner.cost.map, nullptr);
  const OccupancyGrid file = LoadMapFile(kDeployDir + "/hospital/map.yaml");
  const msgs::OccupancyGrid m = MapMessage(file, {1, "map"}, 1);
  EXPECT_FALSE(CheckMap(m, "map", kFar).has_value());
  const auto t0 = std::chrono::steady_clock::now();
  const MapWalls walls = BuildMapWalls(m, s.walls);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("hospital map (%u x %u cells): walls and distance field built in %.1f ms\n", m.width,
              m.height, ms);
  const DistanceField& loaded = *s.planner.cost.map;
  const DistanceField& built = *walls.field;
  EXPECT_EQ(built.lo(), loaded.lo());
  EXPECT_EQ(built.hi(), loaded.hi());
  EXPECT_EQ(built.resolution(), loaded.resolution());
  ASSERT_NE(s.grid, nullptr);
  EXPECT_EQ(walls.grid->cells, s.grid->cells);  // the wall is in both
  long compared = 0;
  for (int j = 0; j < file.height; j += 3) {
    for (int i = 0; i < file.width; i += 3) {
      // Between cell centres too: the interpolation is compared as well.
      const Eigen::Vector2d p = file.origin + file.resolution * Eigen::Vector2d(i + 0.8, j + 0.3);
      const double a = loaded.Distance(p), b = built.Distance(p);
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << p.transpose();
      ASSERT_EQ(loaded.Occupied(p), built.Occupied(p)) << p.transpose();
      ++compared;
    }
  }
  EXPECT_GT(compared, 60000);
  EXPECT_TRUE(built.Occupied({1.0, 1.0}));  // the scenario's wall
  // The simulator's message of the scenario's grid is the same map again.
  EXPECT_TRUE(SameMap(MapMessage(*s.grid, {2, "map"}, 2), MapMessage(*walls.grid, {3, "map"}, 3)));
}

}  // namespace
}  // namespace sigmaplan::nodes
