// Tests of the potential-field agent model (docs/ALGORITHM.md §1).
//
// Reference values are hand-computed from the docs/ALGORITHM.md §1 formulas with the
// standard values tanh(1) = 0.7615941559557649 and tanh(2) = 0.9640275800758169
// (Abramowitz & Stegun table 4.21; also Python's math.tanh). The geometry is
// chosen so that every unit vector is (0.6, 0.8), a 3-4-5 triangle.
#include "predictor/agent_model.h"
#include "predictor/test/test_maps.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace sigmaplan {
namespace {

constexpr double kTanh1 = 0.7615941559557649;
constexpr double kTanh2 = 0.9640275800758169;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The reference values above are rounded to 16 significant digits and the
// code evaluates a handful of flops on O(1) numbers, so 1e-12 leaves three
// orders of magnitude of headroom over roundoff while still catching any
// wrong factor (the smallest deliberate change, e.g. d vs. max(d, 0.01) at
// d >= 0.5, moves the result by more than 1e-3).
constexpr double kFormulaTol = 1e-12;

const Eigen::Vector2d kUnit34(0.6, 0.8);  // unit vector of a 3-4-5 triangle
const std::vector<Circle> kNoObstacles;
const std::vector<Eigen::Vector2d> kNoOthers;

// ---- RobotField -------------------------------------------------------------

TEST(RobotField, HandComputedValueAtDistanceOne) {
  const AgentModelParams params;  // g = 2, d_s = 2
  const Eigen::Vector2d robot(1.0, 1.0);
  const Eigen::Vector2d agent = robot + 1.0 * kUnit34;  // d = 1
  // docs/ALGORITHM.md §1: g tanh(1/d) (x_p - x_r) / d = 2 tanh(1) (0.6, 0.8).
  const Eigen::Vector2d expected = 2.0 * kTanh1 * kUnit34;
  const Eigen::Vector2d field = RobotField(params, agent, robot);
  EXPECT_NEAR(field.x(), expected.x(), kFormulaTol);
  EXPECT_NEAR(field.y(), expected.y(), kFormulaTol);
  // Pointing away from the robot.
  EXPECT_GT(field.dot(agent - robot), 0.0);
  EXPECT_NEAR(field.normalized().dot(kUnit34), 1.0, kFormulaTol);
}

TEST(RobotField, HandComputedValueAtHalfMetre) {
  const AgentModelParams params;
  const Eigen::Vector2d robot(-2.0, 3.0);
  const Eigen::Vector2d agent = robot - 0.5 * kUnit34;  // d = 0.5, agent "below-left"
  const Eigen::Vector2d expected = -2.0 * kTanh2 * kUnit34;  // g tanh(2), away = -unit
  const Eigen::Vector2d field = RobotField(params, agent, robot);
  EXPECT_NEAR(field.x(), expected.x(), kFormulaTol);
  EXPECT_NEAR(field.y(), expected.y(), kFormulaTol);
}

TEST(RobotField, ZeroAtAndBeyondInfluenceRadius) {
  const AgentModelParams params;  // d_s = 2
  const Eigen::Vector2d robot(0.0, 0.0);
  EXPECT_EQ(RobotField(params, Eigen::Vector2d(2.0, 0.0), robot), Eigen::Vector2d::Zero());
  EXPECT_EQ(RobotField(params, 2.0 * kUnit34 * 1.0000001, robot), Eigen::Vector2d::Zero());
  EXPECT_EQ(RobotField(params, Eigen::Vector2d(0.0, -10.0), robot), Eigen::Vector2d::Zero());
  // Just inside it is active (the cut-off is at d_s, not somewhere before).
  EXPECT_GT(RobotField(params, Eigen::Vector2d(1.999, 0.0), robot).norm(), 0.0);
}

TEST(RobotField, FiniteWhenAgentIsOnTheRobot) {
  const AgentModelParams params;
  const Eigen::Vector2d robot(0.3, -0.7);
  const Eigen::Vector2d on_top = RobotField(params, robot, robot);
  EXPECT_TRUE(on_top.allFinite());
  EXPECT_EQ(on_top, Eigen::Vector2d::Zero());  // no direction to push in
  // Below the 0.01 m floor the magnitude is g tanh(100) d / 0.01: finite, <= g.
  const Eigen::Vector2d near = RobotField(params, robot + 1e-3 * kUnit34, robot);
  EXPECT_TRUE(near.allFinite());
  EXPECT_LE(near.norm(), params.gain);
  EXPECT_NEAR(near.norm(), params.gain * std::tanh(100.0) * 1e-3 / 0.01, kFormulaTol);
  EXPECT_TRUE(RobotField(params, robot + 1e-300 * kUnit34, robot).allFinite());
}

// ---- ObstacleField ----------------------------------------------------------

TEST(ObstacleField, HandComputedValueAtHalfMetreClearance) {
  const AgentModelParams params;
  const Circle obstacle{Eigen::Vector2d(-1.0, 2.0), 1.0};
  const Eigen::Vector2d agent = obstacle.center + 1.5 * kUnit34;  // d_c = 1.5, clearance 0.5
  // docs/ALGORITHM.md §1: g tanh(1/(d_c - r)) (x_p - o)/d_c = 2 tanh(2) (0.6, 0.8).
  const Eigen::Vector2d expected = 2.0 * kTanh2 * kUnit34;
  const Eigen::Vector2d field = ObstacleField(params, agent, {obstacle});
  EXPECT_NEAR(field.x(), expected.x(), kFormulaTol);
  EXPECT_NEAR(field.y(), expected.y(), kFormulaTol);
}

TEST(ObstacleField, ZeroAtAndBeyondInfluenceRadiusAndWithoutObstacles) {
  const AgentModelParams params;  // d_s = 2 (by centre distance)
  const Circle obstacle{Eigen::Vector2d(0.0, 0.0), 1.0};
  EXPECT_EQ(ObstacleField(params, Eigen::Vector2d(0.0, 2.0), {obstacle}),
            Eigen::Vector2d::Zero());
  EXPECT_EQ(ObstacleField(params, Eigen::Vector2d(5.0, 0.0), {obstacle}),
            Eigen::Vector2d::Zero());
  EXPECT_GT(ObstacleField(params, Eigen::Vector2d(0.0, 1.999), {obstacle}).norm(), 0.0);
  EXPECT_EQ(ObstacleField(params, Eigen::Vector2d(0.0, 0.5), kNoObstacles),
            Eigen::Vector2d::Zero());
}

TEST(ObstacleField, FiniteInsideAndAtTheCentre) {
  const AgentModelParams params;
  const Circle obstacle{Eigen::Vector2d(1.0, 1.0), 1.0};
  // Inside the circle the clearance is floored at 0.01: magnitude g tanh(100).
  const Eigen::Vector2d inside = ObstacleField(params, obstacle.center + 0.5 * kUnit34, {obstacle});
  EXPECT_TRUE(inside.allFinite());
  EXPECT_NEAR(inside.norm(), params.gain * std::tanh(100.0), kFormulaTol);
  EXPECT_GT(inside.dot(kUnit34), 0.0);  // still pushes outwards
  EXPECT_TRUE(ObstacleField(params, obstacle.center, {obstacle}).allFinite());
}

TEST(ObstacleField, UsesTheObstacleNearestByCentreDistance) {
  const AgentModelParams params;
  const Eigen::Vector2d agent(0.0, 0.0);
  // Nearest by centre distance (1.5 m) but with the larger clearance (1.0 m).
  const Circle near_centre{Eigen::Vector2d(1.5, 0.0), 0.5};
  // Farther by centre distance (1.8 m) but with the nearer boundary (0.3 m).
  const Circle near_boundary{Eigen::Vector2d(0.0, 1.8), 1.5};
  const Eigen::Vector2d both = ObstacleField(params, agent, {near_boundary, near_centre});
  const Eigen::Vector2d only = ObstacleField(params, agent, {near_centre});
  EXPECT_EQ(both, only);
  // Hand value: g tanh(1/1.0) along -x.
  EXPECT_NEAR(both.x(), -2.0 * kTanh1, kFormulaTol);
  EXPECT_NEAR(both.y(), 0.0, kFormulaTol);
}

// ---- DeterministicVelocity --------------------------------------------------

TEST(DeterministicVelocity, ClipsEachAxisSeparately) {
  AgentModelParams params;  // u_max = 4
  const Eigen::Vector2d far_robot(100.0, 100.0);
  params.u_nominal = Eigen::Vector2d(5.0, 1.0);
  // Per-axis clip: (4, 1), not the norm-scaled (3.92, 0.78).
  EXPECT_EQ(DeterministicVelocity(params, Eigen::Vector2d::Zero(), far_robot, kNoObstacles,
                                  kNoOthers, nullptr),
            Eigen::Vector2d(4.0, 1.0));
  params.u_nominal = Eigen::Vector2d(-10.0, 10.0);
  EXPECT_EQ(DeterministicVelocity(params, Eigen::Vector2d::Zero(), far_robot, kNoObstacles,
                                  kNoOthers, nullptr),
            Eigen::Vector2d(-4.0, 4.0));
  // The clip also applies after the robot field is added: u_nom (3.5, 0) plus
  // 2 tanh(1) ~ 1.52 along +x would be 5.02.
  params.u_nominal = Eigen::Vector2d(3.5, 0.0);
  EXPECT_EQ(DeterministicVelocity(params, Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d::Zero(),
                                  kNoObstacles, kNoOthers, nullptr),
            Eigen::Vector2d(4.0, 0.0));
}

TEST(DeterministicVelocity, AttentiveOnlyInsideTheSensingRadius) {
  const AgentModelParams params;  // default modes: 0 attentive within 2 m, 1 otherwise
  const Eigen::Vector2d agent(0.0, 0.0);
  int mode = -1;

  const Eigen::Vector2d inside_robot = agent - 1.0 * kUnit34;  // d = 1
  const Eigen::Vector2d v_in =
      DeterministicVelocity(params, agent, inside_robot, kNoObstacles, kNoOthers, &mode);
  EXPECT_EQ(mode, 0);
  const Eigen::Vector2d expected_in = params.u_nominal + 2.0 * kTanh1 * kUnit34;
  EXPECT_NEAR(v_in.x(), expected_in.x(), kFormulaTol);
  EXPECT_NEAR(v_in.y(), expected_in.y(), kFormulaTol);

  const Eigen::Vector2d v_out = DeterministicVelocity(params, agent, Eigen::Vector2d(0.0, 2.5),
                                                      kNoObstacles, kNoOthers, &mode);
  EXPECT_EQ(mode, 1);
  EXPECT_EQ(v_out, params.u_nominal);

  // docs/ALGORITHM.md §1: the region is ||x_p - x_r|| <= d_s, so the boundary is attentive.
  DeterministicVelocity(params, agent, Eigen::Vector2d(2.0, 0.0), kNoObstacles, kNoOthers, &mode);
  EXPECT_EQ(mode, 0);
}

TEST(DeterministicVelocity, AddsTheNearestObstacleField) {
  const AgentModelParams params;
  const Eigen::Vector2d agent(0.0, 0.0);
  const Circle near_centre{Eigen::Vector2d(1.5, 0.0), 0.5};
  const Circle near_boundary{Eigen::Vector2d(0.0, 1.8), 1.5};
  const Eigen::Vector2d v =
      DeterministicVelocity(params, agent, Eigen::Vector2d(50.0, 50.0),
                            {near_boundary, near_centre}, kNoOthers, nullptr);
  // u_nom (3, 0) + g tanh(1) (-1, 0) from the obstacle nearest by centre.
  EXPECT_NEAR(v.x(), 3.0 - 2.0 * kTanh1, kFormulaTol);
  EXPECT_NEAR(v.y(), 0.0, kFormulaTol);
}

// ---- Mode sets ----------------------------------------------------------------

class FieldOfViewModes : public ::testing::Test {
 protected:
  FieldOfViewModes() {
    params_.modes = {
        Mode{"attentive", {Activation{Activation::Kind::kFieldOfView, 2.0, kPi / 4}}, true},
        Mode{"inattentive", {}, false}};
    ValidateAgentModel(params_);
  }
  // The agent at the origin walks along +x (u_nom = (3, 0), no obstacles),
  // so its heading is +x.
  int ModeWithRobotAt(const Eigen::Vector2d& robot) const {
    int mode = -1;
    DeterministicVelocity(params_, Eigen::Vector2d::Zero(), robot, kNoObstacles, kNoOthers, &mode);
    EXPECT_EQ(mode, ActiveMode(params_, Eigen::Vector2d::Zero(), params_.u_nominal, robot));
    return mode;
  }
  static Eigen::Vector2d Polar(double r, double angle) {
    return r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  AgentModelParams params_;
};

TEST_F(FieldOfViewModes, RobotAheadWithinRangeIsSeen) {
  EXPECT_EQ(ModeWithRobotAt(Eigen::Vector2d(1.5, 0.0)), 0);
  EXPECT_EQ(ModeWithRobotAt(Polar(1.5, kPi / 6)), 0);   // 30 deg off the heading
  EXPECT_EQ(ModeWithRobotAt(Polar(1.5, -kPi / 6)), 0);  // both sides
}

TEST_F(FieldOfViewModes, RobotBehindOrOutsideTheConeIsNotSeen) {
  EXPECT_EQ(ModeWithRobotAt(Eigen::Vector2d(-1.5, 0.0)), 1);  // behind
  EXPECT_EQ(ModeWithRobotAt(Polar(1.5, kPi / 3)), 1);         // 60 deg > 45 deg
  EXPECT_EQ(ModeWithRobotAt(Eigen::Vector2d(0.0, 1.0)), 1);   // beside
}

TEST_F(FieldOfViewModes, RobotAheadBeyondRangeIsNotSeen) {
  EXPECT_EQ(ModeWithRobotAt(Eigen::Vector2d(2.5, 0.0)), 1);
}

TEST_F(FieldOfViewModes, TheRobotFieldActsOnlyWhenSeen) {
  // Ahead: the field slows the agent down. Behind: the agent ignores the robot.
  const Eigen::Vector2d ahead = DeterministicVelocity(
      params_, Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0), kNoObstacles, kNoOthers, nullptr);
  EXPECT_NEAR(ahead.x(), 3.0 - 2.0 * kTanh1, kFormulaTol);
  const Eigen::Vector2d behind = DeterministicVelocity(
      params_, Eigen::Vector2d::Zero(), Eigen::Vector2d(-1.0, 0.0), kNoObstacles, kNoOthers,
      nullptr);
  EXPECT_EQ(behind, params_.u_nominal);
}

TEST(CustomModes, FirstMatchingModeWinsAndActivationsAreConjunctive) {
  AgentModelParams params;
  params.modes = {
      // Mode 0: robot in the forward cone *and* within 1 m.
      Mode{"startled",
           {Activation{Activation::Kind::kFieldOfView, 3.0, kPi / 4},
            Activation{Activation::Kind::kSensingRadius, 1.0, kPi}},
           true},
      // Mode 1: robot within 3 m in any direction; contains mode 0's region.
      Mode{"alert", {Activation{Activation::Kind::kSensingRadius, 3.0, kPi}}, true},
      Mode{"inattentive", {}, false}};
  ASSERT_NO_THROW(ValidateAgentModel(params));
  const Eigen::Vector2d agent(0.0, 0.0);
  const Eigen::Vector2d heading(1.0, 0.0);
  // Ahead at 0.5 m: modes 0 and 1 both hold; the first one is chosen.
  EXPECT_EQ(ActiveMode(params, agent, heading, Eigen::Vector2d(0.5, 0.0)), 0);
  // Ahead at 2.5 m: mode 0's cone holds but its 1 m radius does not (AND).
  EXPECT_EQ(ActiveMode(params, agent, heading, Eigen::Vector2d(2.5, 0.0)), 1);
  // Behind at 0.5 m: mode 0's radius holds but its cone does not (AND).
  EXPECT_EQ(ActiveMode(params, agent, heading, Eigen::Vector2d(-0.5, 0.0)), 1);
  // Behind at 5 m: neither; the catch-all last mode.
  EXPECT_EQ(ActiveMode(params, agent, heading, Eigen::Vector2d(-5.0, 0.0)), 2);
  // DeterministicVelocity reports the same index (its heading is u_nom = +x).
  int mode = -1;
  DeterministicVelocity(params, agent, Eigen::Vector2d(-0.5, 0.0), kNoObstacles, kNoOthers, &mode);
  EXPECT_EQ(mode, 1);
  DeterministicVelocity(params, agent, Eigen::Vector2d(0.5, 0.0), kNoObstacles, kNoOthers, &mode);
  EXPECT_EQ(mode, 0);
}

// ---- VelocityNoiseVariance ----------------------------------------------------

TEST(VelocityNoiseVariance, StateDependentAtSeveralSpeeds) {
  const AgentModelParams params;  // alpha = 80 (4/dt, dt = 0.05), beta = 1
  ASSERT_EQ(params.noise, NoiseModel::kStateDependent);
  // sigma^2 = alpha tanh(beta / |v|); |v| = 0.5, 1 and 5 (a 3-4-5 velocity).
  EXPECT_NEAR(VelocityNoiseVariance(params, 0.5 * kUnit34), 80.0 * kTanh2, 80.0 * kFormulaTol);
  EXPECT_NEAR(VelocityNoiseVariance(params, Eigen::Vector2d(0.0, -1.0)), 80.0 * kTanh1,
              80.0 * kFormulaTol);
  EXPECT_NEAR(VelocityNoiseVariance(params, Eigen::Vector2d(3.0, 4.0)),
              80.0 * std::tanh(1.0 / 5.0), 80.0 * kFormulaTol);
  // Faster agents are less noisy.
  EXPECT_LT(VelocityNoiseVariance(params, Eigen::Vector2d(4.0, 0.0)),
            VelocityNoiseVariance(params, Eigen::Vector2d(1.0, 0.0)));
}

TEST(VelocityNoiseVariance, ZeroSpeedGivesAlphaExactly) {
  AgentModelParams params;
  params.noise_alpha = 37.5;
  EXPECT_EQ(VelocityNoiseVariance(params, Eigen::Vector2d::Zero()), 37.5);
  EXPECT_EQ(VelocityNoiseVariance(params, Eigen::Vector2d(1e-300, 0.0)), 37.5);
  EXPECT_EQ(VelocityNoiseVariance(params, Eigen::Vector2d(-0.0, 0.0)), 37.5);
}

TEST(VelocityNoiseVariance, ConstantModelIgnoresTheVelocity) {
  AgentModelParams params;
  params.noise = NoiseModel::kConstant;
  params.noise_constant_variance = 4.0;
  for (const Eigen::Vector2d& v : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, 0.0),
                                   Eigen::Vector2d(3.0, 4.0)}) {
    EXPECT_EQ(VelocityNoiseVariance(params, v), 4.0);
  }
}

// ---- ValidateAgentModel -------------------------------------------------------

// Expects ValidateAgentModel to throw std::invalid_argument whose message
// contains `field`.
void ExpectRejected(const AgentModelParams& params, const std::string& field) {
  SCOPED_TRACE("field " + field);
  try {
    ValidateAgentModel(params);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ValidateAgentModel, AcceptsTheDefaults) {
  EXPECT_NO_THROW(ValidateAgentModel(AgentModelParams{}));
}

TEST(ValidateAgentModel, EachBadValueNamesItsField) {
  AgentModelParams p;
  p.gain = -1.0;
  ExpectRejected(p, "agent_model.gain");

  p = AgentModelParams{};
  p.influence_radius = 0.0;
  ExpectRejected(p, "agent_model.influence_radius");

  p = AgentModelParams{};
  p.u_max = kNan;
  ExpectRejected(p, "agent_model.u_max");

  p = AgentModelParams{};
  p.noise_beta = 0.0;
  ExpectRejected(p, "agent_model.noise_beta");

  p = AgentModelParams{};
  p.modes = {Mode{"attentive", {Activation{}}, true}};  // last mode has activations
  ExpectRejected(p, "agent_model.modes");

  p = AgentModelParams{};
  p.modes = {Mode{"attentive", {Activation{Activation::Kind::kFieldOfView, 2.0, kPi + 0.1}}, true},
             Mode{"inattentive", {}, false}};
  ExpectRejected(p, "half_angle");

  p = AgentModelParams{};
  p.modes = {Mode{"attentive", {Activation{Activation::Kind::kSensingRadius, -1.0, kPi}}, true},
             Mode{"inattentive", {}, false}};
  ExpectRejected(p, "range");

  p = AgentModelParams{};
  p.modes.clear();
  ExpectRejected(p, "agent_model.modes");
}

// The walls of a map push like an obstacle: g tanh(1/h) straight away from
// the nearest wall within d_s, nothing beyond; a closer circle wins.
TEST(ObstacleField, WallsOfAMap) {
  OccupancyGrid g = testing::FreeGrid(0.05, {-5.0, -5.0}, 200, 200);
  for (int i = 0; i < 200; ++i) g.cells[100 * 200 + i] = 100;  // y in [0, 0.05)
  const DistanceField map(g);
  AgentModelParams params;
  const Eigen::Vector2d above(0.3, 0.55);  // 0.5 m above the wall
  const Eigen::Vector2d f = ObstacleField(params, above, {}, &map);
  EXPECT_NEAR(f.x(), 0.0, 1e-9);
  EXPECT_NEAR(f.y(), params.gain * std::tanh(1.0 / 0.5), 1e-9);
  EXPECT_EQ(ObstacleField(params, {0.3, 3.0}, {}, &map), Eigen::Vector2d::Zero());  // beyond d_s
  // A circle whose boundary is closer (0.2 m) than the wall: the circle's field.
  const std::vector<Circle> circle{Circle{{0.3, 1.05}, 0.3}};
  EXPECT_EQ(ObstacleField(params, above, circle, &map), ObstacleField(params, above, circle));
}

}  // namespace
}  // namespace sigmaplan
