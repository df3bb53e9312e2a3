#include "services/config/map_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "services/config/scenario_config.h"

namespace sigmaplan {
namespace {

const std::string kDeployDir = SIGMAPLAN_DEPLOY_CONFIG_DIR;

class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("sigmaplan_map_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string ErrorOf(const std::string& yaml) {
    try {
      LoadMapFile(Write("m.yaml", yaml));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

// A 3 x 2 P2 image: the top row (image row 0) becomes grid row 1.
TEST_F(MapFileTest, TrinaryThresholdsAndRowOrder) {
  Write("m.pgm", "P2\n# a comment\n3 2\n255\n0 254 205\n255 100 60\n");
  const OccupancyGrid g =
      LoadMapFile(Write("m.yaml",
                        "image: m.pgm\nmode: trinary\nresolution: 0.5\norigin: [-1.0, 2.0, 0]\n"
                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n"));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.resolution, 0.5);
  EXPECT_EQ(g.origin, Eigen::Vector2d(-1.0, 2.0));
  // p = (255 - v) / 255: 0 -> 1 occupied, 254 -> 0.004 free, 205 -> 0.196 free
  // (< 0.25), 255 -> 0 free, 100 -> 0.61 unknown, 60 -> 0.76 occupied.
  const std::vector<std::int8_t> want{0, -1, 100, 100, 0, 0};
  EXPECT_EQ(g.cells, want);
  // Negated: p = v / 255.
  const OccupancyGrid n =
      LoadMapFile(Write("n.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n"));
  EXPECT_EQ(n.cells[3], 0);    // top-left pixel 0 -> p 0: free
  EXPECT_EQ(n.cells[4], 100);  // its neighbour 254 -> 0.996: occupied
}

TEST_F(MapFileTest, ErrorsNameFileLineAndKey) {
  Write("m.pgm", std::string("P5\n2 2\n255\n\0\0\0\0", 15));
  const std::string yaml = (dir_ / "m.yaml").string();
  EXPECT_EQ(ErrorOf("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n"),
            yaml + ":2: resolution: must be > 0");
  EXPECT_EQ(ErrorOf("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n"),
            yaml + ":3: origin: expected [x, y, yaw], got '[0, 0]'");
  EXPECT_EQ(ErrorOf("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n"),
            yaml + ":3: origin: a rotated map (yaw != 0) is not supported");
  EXPECT_EQ(ErrorOf("image: m.pgm\nresolution: x\norigin: [0, 0, 0]\n"),
            yaml + ":2: resolution: expected a finite number, got 'x'");
  EXPECT_EQ(ErrorOf("resolution: 0.05\norigin: [0, 0, 0]\n"), yaml + ": image: must be set");
  EXPECT_EQ(ErrorOf("image: m.pgm\nmode: raw\nresolution: 0.05\norigin: [0, 0, 0]\n"),
            yaml + ":2: mode: must be trinary or scale, got 'raw'");
  EXPECT_EQ(ErrorOf("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\n"),
            yaml + ":4: free_thresh: must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  Write("short.pgm", std::string("P5\n4 4\n255\n\0\0", 13));
  EXPECT_EQ(ErrorOf("image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
            (dir_ / "short.pgm").string() + ": 2 of 16 pixels");
  Write("bad.pgm", "P6\n4 4\n255\n");
  EXPECT_EQ(ErrorOf("image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
            (dir_ / "bad.pgm").string() + ": not a PGM image (magic 'P6'; expected P5 or P2)");
}

// The hospital: its size, and the corridor at x = 5 m free with walls on
// both sides within a few metres; the robot's start (0, 2.2) is free.
TEST(HospitalMap, LoadsWithItsCorridors) {
  const OccupancyGrid g = LoadMapFile(kDeployDir + "/hospital/map.yaml");
  EXPECT_EQ(g.width, 506);
  EXPECT_EQ(g.height, 1097);
  EXPECT_EQ(g.resolution, 0.05);
  EXPECT_EQ(g.origin, Eigen::Vector2d(-12.5, -33.6));
  const DistanceField field(g);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.0, 2.2), Eigen::Vector2d(5.0, -10.0),
                                   Eigen::Vector2d(5.0, -20.0), Eigen::Vector2d(0.0, 11.0)}) {
    EXPECT_FALSE(field.Occupied(p)) << p.transpose();
    EXPECT_GT(field.Distance(p), 0.3) << p.transpose();
    EXPECT_LT(field.Distance(p), 4.0) << p.transpose();
  }
}

}  // namespace
}  // namespace sigmaplan

namespace sigmaplan {
namespace {

// The hospital scenario names the map relative to itself; its people walk
// their routes in loops; the generator and the committed file agree.
TEST(HospitalScenario, LoadsTheMapAndTheRoutes) {
  const Scenario s = LoadScenarioFile(kDeployDir + "/hospital.pbtxt");
  ASSERT_NE(s.planner.cost.map, nullptr);
  EXPECT_FALSE(s.planner.cost.map->Occupied(s.robot_start.head<2>()));
  EXPECT_FALSE(s.planner.cost.map->Occupied(s.planner.cost.goal));
  ASSERT_EQ(s.agents.size(), 9u);
  for (const AgentStart& a : s.agents) {
    EXPECT_TRUE(a.loop);
    EXPECT_FALSE(a.route.empty());
    EXPECT_EQ(a.speed, 1.0);
  }
  EXPECT_TRUE(s.planner.prediction.nominal_from_belief);
  EXPECT_EQ(s.planner.robot.kind, RobotKind::kUnicycle);
}

// Walls drawn into the map must lie on it; the map's own cells stay.
TEST(HospitalScenario, WallsAreDrawnIntoTheMap) {
  const std::string map = "world { map: \"hospital/map.yaml\" ";
  const Scenario plain = ParseScenarioText(map + "}", kDeployDir + "/x.pbtxt");
  const Scenario walled = ParseScenarioText(
      map + "walls { points { x: 0 y: 1 } points { x: 1 y: 1 } } }", kDeployDir + "/x.pbtxt");
  EXPECT_FALSE(plain.planner.cost.map->Occupied({0.5, 1.0}));
  EXPECT_TRUE(walled.planner.cost.map->Occupied({0.5, 1.0}));
  // Both kept as given, for drawing: the map resolved against the file's folder.
  EXPECT_EQ(plain.map_file, kDeployDir + "/hospital/map.yaml");
  EXPECT_TRUE(plain.walls.empty());
  ASSERT_EQ(walled.walls.size(), 1u);
  EXPECT_EQ(walled.walls[0].points.size(), 2u);
  EXPECT_EQ(walled.planner.cost.map->lo(), plain.planner.cost.map->lo());
  for (const std::string& extra :
       {std::string("walls { points { x: 0 y: 1 } points { x: 100 y: 1 } } }"),
        std::string("wall_resolution: 0.1 }")}) {
    try {
      ParseScenarioText(map + extra, kDeployDir + "/x.pbtxt");
      ADD_FAILURE() << "no error for " << extra;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("world.walls[0].points[1]: (100, 1) lies outside the map") !=
                      std::string::npos ||
                  what.find("world.wall_resolution: applies only without a map") !=
                      std::string::npos)
          << what;
    }
  }
}

TEST(HospitalScenario, AMissingMapIsAConfigError) {
  try {
    ParseScenarioText("world { map: \"no_such_map.yaml\" }", kDeployDir + "/x.pbtxt");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_map.yaml: cannot open the map file"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sigmaplan
