// Tests of the Expansion-Compression Unscented Transform and the per-agent
// prediction steps (docs/ALGORITHM.md §2, §3).
#include "predictor/ecut.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "predictor/test/random_matrices.h"

namespace sigmaplan {
namespace {

// Closed form vs. explicit expansion: algebraically identical
// (docs/ALGORITHM.md §2); the explicit route sums (2n+1)^2 <= 49 products
// after a Cholesky per child, on O(1..10) numbers, so roundoff is ~1e-15
// relative and 1e-12 (the brief's figure) leaves a thousandfold headroom.
constexpr double kClosedFormRelTol = 1e-12;

// Two evaluations of the same formula (e.g. EcutStep's 2-D specialisation of
// the closed form vs. EcutClosedForm) that differ only in the order of a few
// O(1) terms: a few ulp; 1e-14 is ~50 ulp, far below any modelling change.
constexpr double kSameSumsTol = 1e-14;

constexpr double kDt = 0.05;  // [s] docs/ALGORITHM.md §5

const std::vector<Eigen::Vector2d> kNoOthers;

using testing::RandomCovariance;
using testing::RandomMatrix;

// The case-1 agent model with the paper's noise alpha = 4/dt = 80 (docs/ALGORITHM.md §1).
AgentModelParams CaseOneModel() {
  AgentModelParams model;
  model.noise_alpha = 4.0 / kDt;
  return model;
}

// A model that never attends to the robot: the "wrong model" of ecut-unaware.
AgentModelParams UnawareModel() {
  AgentModelParams model = CaseOneModel();
  model.modes = {Mode{"inattentive", {}, false}};
  return model;
}

// Context for an agent in a world without obstacles.
class EcutStepTest : public ::testing::Test {
 protected:
  EcutStepTest() : model_(CaseOneModel()) {
    ctx_.model = &model_;
    ctx_.obstacles = &obstacles_;
    ctx_.weights = ComputeUtWeights(2, UtParams{});
    ctx_.dt = kDt;
  }

  Sigma2 Points(const Eigen::Vector2d& mean, const Eigen::Matrix2d& cov) const {
    return SigmaPoints2(mean, cov, ctx_.weights, nullptr);
  }

  // Runs `steps` ECUT steps with the robot fixed at `robot`, chaining the
  // returned sigma points; returns the last moments and the attentive count
  // of the first step.
  AgentMoments Propagate(Switching switching, Sigma2 points, const Eigen::Vector2d& robot,
                         int steps, int* first_attentive = nullptr) const {
    AgentMoments moments;
    for (int k = 0; k < steps; ++k) {
      int attentive = -1;
      points = EcutStep(ctx_, switching, points, robot, kNoOthers, &moments, &attentive, nullptr);
      if (k == 0 && first_attentive != nullptr) *first_attentive = attentive;
    }
    return moments;
  }

  AgentModelParams model_;
  std::vector<Circle> obstacles_;
  PredictionContext ctx_;
};

// ---- Closed form == expansion + compression ---------------------------------

TEST(EcutClosedForm, EqualsExplicitExpansionAndCompression) {
  constexpr std::uint64_t kSeed = 0xec070001;
  std::cout << "[ seed ] EcutClosedForm.EqualsExplicitExpansionAndCompression seed = " << kSeed
            << "\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);
  constexpr int kTrials = 20;
  // The defaults of docs/ALGORITHM.md §2 and another kappa; the identity
  // needs alpha^2 = 1 + beta.
  for (const UtParams& p : {UtParams{}, UtParams{1.0, 0.0, 2.0}}) {
    for (int n : {2, 3}) {
      const UtWeights w = ComputeUtWeights(n, p);
      for (int trial = 0; trial < kTrials; ++trial) {
        SCOPED_TRACE("kappa = " + std::to_string(p.kappa) + ", n = " + std::to_string(n) +
                     ", trial " + std::to_string(trial));
        const Eigen::MatrixXd parents =
            SigmaPoints(RandomMatrix(rng, n, 1), RandomCovariance(rng, n), w, nullptr);
        std::vector<Eigen::VectorXd> f;
        std::vector<Eigen::MatrixXd> q;
        for (int i = 0; i < 2 * n + 1; ++i) {
          f.push_back(parents.col(i) + RandomMatrix(rng, n, 1));  // any map will do
          q.push_back(RandomCovariance(rng, n));
        }
        RepairStats stats;
        const WeightedPoints expanded = ExpandSigmaPoints(parents, w, f, q, &stats);
        ASSERT_EQ(expanded.points.cols(), (2 * n + 1) * (2 * n + 1));
        Eigen::VectorXd mean_explicit, mean_closed;
        Eigen::MatrixXd cov_explicit, cov_closed;
        CompressPoints(expanded, &mean_explicit, &cov_explicit);
        EcutClosedForm(w, f, q, &mean_closed, &cov_closed);
        EXPECT_LE((mean_explicit - mean_closed).norm(), kClosedFormRelTol * mean_closed.norm());
        EXPECT_LE((cov_explicit - cov_closed).norm(), kClosedFormRelTol * cov_closed.norm());
        EXPECT_EQ(stats.jittered + stats.non_finite, 0);
      }
    }
  }
}

TEST_F(EcutStepTest, MomentsAreTheClosedFormOfItsOwnExpansion) {
  // EcutStep maps sigma point i to N(s_i + dt v_i, dt^2 sigma^2(v_i) I), v_i
  // the deterministic velocity under its own mode; its moments must be
  // EcutClosedForm of exactly that.
  const Sigma2 s = Points(Eigen::Vector2d(0.0, 0.0),
                          (Eigen::Matrix2d() << 0.2, 0.05, 0.05, 0.3).finished());
  const Eigen::Vector2d robot(1.75, 1.0);  // some points attentive, some not
  AgentMoments moments;
  int attentive = -1;
  EcutStep(ctx_, Switching::kPerSigmaPoint, s, robot, kNoOthers, &moments, &attentive, nullptr);
  ASSERT_GT(attentive, 0);
  ASSERT_LT(attentive, kSigma2);
  std::vector<Eigen::VectorXd> f;
  std::vector<Eigen::MatrixXd> q;
  for (const Eigen::Vector2d& point : s) {
    const Eigen::Vector2d v = DeterministicVelocity(model_, point, robot, obstacles_, kNoOthers,
                                                    nullptr);
    f.push_back(point + kDt * v);
    q.push_back(kDt * kDt * VelocityNoiseVariance(model_, v) * Eigen::Matrix2d::Identity());
  }
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  EcutClosedForm(ctx_.weights, f, q, &mean, &cov);
  EXPECT_LE((moments.mean - mean).cwiseAbs().maxCoeff(), kSameSumsTol);
  EXPECT_LE((moments.cov - cov).cwiseAbs().maxCoeff(), kSameSumsTol);
}

// ---- ECUT vs Monte Carlo of the hybrid model ----------------------------------

// Sample mean, covariance and their standard errors of a particle cloud.
struct CloudMoments {
  Eigen::Vector2d mean;
  Eigen::Matrix2d cov;
  Eigen::Vector2d mean_se;  // sqrt(cov_ii / N)
  Eigen::Matrix2d cov_se;   // sqrt(Var[d_i d_j] / N), from the sample fourth moments
};

CloudMoments Moments(const std::vector<Eigen::Vector2d>& particles) {
  const double n = static_cast<double>(particles.size());
  CloudMoments m;
  m.mean.setZero();
  for (const Eigen::Vector2d& p : particles) m.mean += p;
  m.mean /= n;
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d sum_sq = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : particles) {
    const Eigen::Matrix2d dd = (p - m.mean) * (p - m.mean).transpose();
    sum += dd;
    sum_sq += dd.cwiseProduct(dd);
  }
  m.cov = sum / (n - 1.0);
  const Eigen::Matrix2d second = sum / n;
  m.mean_se = (m.cov.diagonal() / n).cwiseSqrt();
  m.cov_se = ((sum_sq / n - second.cwiseProduct(second)) / n).cwiseSqrt();
  return m;
}

// One step of the hybrid model for every particle, written out here from
// docs/ALGORITHM.md §1 independently of ParticleStep:
// x += dt (v(x) + sigma(v) w), w ~ N(0, I).
void HybridModelStep(const AgentModelParams& model, const Eigen::Vector2d& robot,
                     std::mt19937_64& rng, std::vector<Eigen::Vector2d>* particles) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::vector<Circle> no_obstacles;
  for (Eigen::Vector2d& p : *particles) {
    const Eigen::Vector2d v = DeterministicVelocity(model, p, robot, no_obstacles, kNoOthers,
                                                    nullptr);
    const double sd = std::sqrt(VelocityNoiseVariance(model, v));
    const double wx = normal(rng);
    const double wy = normal(rng);
    p += kDt * (v + sd * Eigen::Vector2d(wx, wy));
  }
}

// Tracks, over the steps, the worst ratio of error to bound, where the bound
// is se_term + allowance * scale, and the allowance that would have been needed.
struct Worst {
  double ratio{0.0};
  double error{0.0};
  double bound{0.0};
  int step{-1};
  double needed_allowance{0.0};  // max over steps of (error - se_term) / scale
  void Update(double e, double se_term, double allowance, double scale, int k) {
    const double b = se_term + allowance * scale;
    if (e / b > ratio) {
      ratio = e / b;
      error = e;
      bound = b;
      step = k;
    }
    needed_allowance = std::max(needed_allowance, (e - se_term) / scale);
  }
  std::string Describe(double allowance) const {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "error %.4g vs bound %.4g (ratio %.3f) at step %d; allowance needed %.4f, "
                  "given %.4f",
                  error, bound, ratio, step, needed_allowance, allowance);
    return buf;
  }
};

// Statistical part of the bounds: 4 standard errors. Per check that is a
// two-sided false-alarm probability of 6.3e-5 for a normal estimate; over the
// 20 steps x 5 checked numbers below, < 0.7% in all (union bound) — and the
// UT allowance below adds more room. The seed is fixed, so the run is
// reproducible either way.
constexpr double kStandardErrors = 4.0;

// Approximation part of the bounds. The UT is exact for affine maps only; the
// hybrid model is not affine (tanh potential field, the switch at the 2 m
// radius, speed-dependent noise), and ECUT refits a Gaussian at every step,
// so ECUT's first two moments follow MC's only to first order, with an error
// that compounds over the steps (the covariance error peaks at the last step).
// Observed with this seed and path (printed as "allowance needed"): mean
// 0.012 sqrt(tr Sigma) and covariance 0.031 tr Sigma beyond the 4-SE term;
// over 8 other seeds the worst error/bound ratio was 0.72. The allowances
// below give about a factor of 2 on that, stay small against the spread
// (2.5% of the standard deviation, 5% of the variance), and are tight enough
// that MC of a model without the robot term breaks them (needs 0.12 and 0.15).
constexpr double kMeanAllowance = 0.025;  // x sqrt(trace of the MC covariance) [m]
constexpr double kCovAllowance = 0.05;    // x trace of the MC covariance [m^2]

TEST(EcutVsMonteCarlo, MomentsAgreeWithTheHybridModelAlongACrossingPath) {
  constexpr std::uint64_t kSeed = 0xec07c0de;
  constexpr int kParticles = 100000;
  constexpr int kSteps = 20;
  constexpr double kInitialVariance = 0.05;  // [m^2] per axis, docs/ALGORITHM.md §5
  std::cout << "[ seed ] EcutVsMonteCarlo seed = " << kSeed << ", " << kParticles
            << " particles\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);

  const AgentModelParams model = CaseOneModel();
  const AgentModelParams unaware = UnawareModel();
  const std::vector<Circle> no_obstacles;
  const PredictionContext ctx{&model, &no_obstacles, nullptr, ComputeUtWeights(2, UtParams{}), kDt,
                              false};

  // The agent walks along +x at ~3 m/s from the origin; the robot drives
  // along y = 0.8 towards it at 1 m/s. Distance from the robot to the mean:
  // 3.7 m at the start, inside 2 m from step 9, ~1 m at step 20 (printed).
  const Eigen::Vector2d robot_start(3.6, 0.8);
  const Eigen::Vector2d robot_velocity(-1.0, 0.0);  // [m/s]

  Sigma2 sigma = SigmaPoints2(Eigen::Vector2d::Zero(),
                              kInitialVariance * Eigen::Matrix2d::Identity(), ctx.weights, nullptr);
  std::vector<Eigen::Vector2d> cloud(kParticles);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Vector2d& p : cloud) {
    const double x = normal(rng);
    const double y = normal(rng);
    p = std::sqrt(kInitialVariance) * Eigen::Vector2d(x, y);
  }
  std::vector<Eigen::Vector2d> wrong_cloud = cloud;

  Worst mean_worst, cov_worst, wrong_mean_worst, wrong_cov_worst;
  int first_inside = -1;
  double last_distance = 0.0;
  RepairStats stats;
  for (int k = 0; k < kSteps; ++k) {
    const Eigen::Vector2d robot = robot_start + k * kDt * robot_velocity;
    AgentMoments ecut;
    sigma = EcutStep(ctx, Switching::kPerSigmaPoint, sigma, robot, kNoOthers, &ecut, nullptr,
                     &stats);
    HybridModelStep(model, robot, rng, &cloud);
    HybridModelStep(unaware, robot, rng, &wrong_cloud);

    // Both clouds are judged by the same form of bound, each from its own
    // spread and standard errors.
    const auto check = [&](const CloudMoments& mc, Worst* mean_w, Worst* cov_w) {
      const double spread = std::sqrt(mc.cov.trace());
      for (int i = 0; i < 2; ++i) {
        mean_w->Update(std::abs(ecut.mean(i) - mc.mean(i)), kStandardErrors * mc.mean_se(i),
                       kMeanAllowance, spread, k);
        for (int j = i; j < 2; ++j) {
          cov_w->Update(std::abs(ecut.cov(i, j) - mc.cov(i, j)),
                        kStandardErrors * mc.cov_se(i, j), kCovAllowance, mc.cov.trace(), k);
        }
      }
    };
    const CloudMoments mc = Moments(cloud);
    check(mc, &mean_worst, &cov_worst);
    check(Moments(wrong_cloud), &wrong_mean_worst, &wrong_cov_worst);

    last_distance = (robot - mc.mean).norm();
    if (first_inside < 0 && last_distance < model.influence_radius) first_inside = k;
  }
  std::cout << "[ ecut vs mc ] robot within 2 m of the MC mean from step " << first_inside
            << ", distance at the end " << last_distance << " m\n"
            << "[ ecut vs mc ] mean:       " << mean_worst.Describe(kMeanAllowance) << "\n"
            << "[ ecut vs mc ] covariance: " << cov_worst.Describe(kCovAllowance) << "\n"
            << "[ ecut vs unaware mc ] mean:       " << wrong_mean_worst.Describe(kMeanAllowance)
            << "\n"
            << "[ ecut vs unaware mc ] covariance: " << wrong_cov_worst.Describe(kCovAllowance)
            << "\n";

  // Preconditions: the path crosses into the sensing radius, and ECUT never
  // needed a repair.
  EXPECT_GT(first_inside, 0) << "the robot must start outside the sensing radius";
  EXPECT_LT(last_distance, 1.5) << "the robot must end well inside the sensing radius";
  EXPECT_EQ(stats.jittered + stats.non_finite, 0);

  EXPECT_LE(mean_worst.ratio, 1.0) << mean_worst.Describe(kMeanAllowance);
  EXPECT_LE(cov_worst.ratio, 1.0) << cov_worst.Describe(kCovAllowance);
  // The bounds mean something: Monte Carlo of a model without the robot term
  // violates them, in the mean and in the covariance.
  EXPECT_GT(wrong_mean_worst.ratio, 1.0) << wrong_mean_worst.Describe(kMeanAllowance);
  EXPECT_GT(wrong_cov_worst.ratio, 1.0) << wrong_cov_worst.Describe(kCovAllowance);
}

// ---- The paper's Fig. 1: some sigma points see the robot, the mean does not ----

// A belief whose mean is just outside the 2 m radius (2.016 m from the robot)
// while its spread (0.2 m^2 per axis, sigma points sqrt(3 * 0.2) = 0.77 m out)
// puts two sigma points inside. The robot stands diagonally ahead of the agent,
// which walks past it.
class FigureOneTest : public EcutStepTest {
 protected:
  static constexpr double kVariance = 0.2;  // [m^2] per axis
  const Eigen::Vector2d robot_{1.75, 1.0};
  const Eigen::Vector2d mean_{0.0, 0.0};
  Sigma2 Start() const { return Points(mean_, kVariance * Eigen::Matrix2d::Identity()); }
};

// Differences must be far above roundoff (1e-16) to count: 1 mm for a mean
// (the expected shift is ~w dt |PF| = 2/6 * 0.05 s * ~1 m/s ~ 17 mm) and
// 0.1% for a trace or determinant.
constexpr double kMeaningfulShift = 1e-3;        // [m]
constexpr double kMeaningfulWidening = 1.001;    // ratio

void ExpectWider(const AgentMoments& aware, const AgentMoments& mean_based) {
  std::cout << "[ fig1 ] trace " << aware.cov.trace() << " vs " << mean_based.cov.trace()
            << ", det " << aware.cov.determinant() << " vs " << mean_based.cov.determinant()
            << "\n";
  EXPECT_GT(aware.cov.trace(), kMeaningfulWidening * mean_based.cov.trace());
  EXPECT_GT(aware.cov.determinant(), kMeaningfulWidening * mean_based.cov.determinant());
}

TEST_F(FigureOneTest, PreconditionMeanOutsideSomePointsInside) {
  ASSERT_GT((mean_ - robot_).norm(), model_.influence_radius);
  int aware_points = -1;
  int mean_points = -1;
  Propagate(Switching::kPerSigmaPoint, Start(), robot_, 1, &aware_points);
  Propagate(Switching::kMean, Start(), robot_, 1, &mean_points);
  EXPECT_GT(aware_points, 0);
  EXPECT_LT(aware_points, kSigma2);
  EXPECT_EQ(mean_points, 0);
}

TEST_F(FigureOneTest, PerSigmaPointSwitchingShiftsTheMeanAndWidensAfterOneStep) {
  const AgentMoments aware = Propagate(Switching::kPerSigmaPoint, Start(), robot_, 1);
  const AgentMoments mean_based = Propagate(Switching::kMean, Start(), robot_, 1);
  const Eigen::Vector2d shift = aware.mean - mean_based.mean;
  EXPECT_GT(shift.norm(), kMeaningfulShift);
  EXPECT_GT(shift.dot(mean_ - robot_), 0.0) << "shifted towards the robot: " << shift.transpose();
  // Wider: the attentive points are slowed down by the robot ahead of them,
  // and slower agents are noisier (sigma^2 = alpha tanh(beta/|v|)).
  ExpectWider(aware, mean_based);
}

TEST_F(FigureOneTest, PerSigmaPointSwitchingStaysWiderAfterTenSteps) {
  // By step 2 the kMean belief has walked inside the radius and attends too,
  // but it moves all points alike; per-sigma-point switching gives each point
  // its own response (the three ellipses of Fig. 1), and the compressed
  // belief covers their spread.
  const AgentMoments aware = Propagate(Switching::kPerSigmaPoint, Start(), robot_, 10);
  const AgentMoments mean_based = Propagate(Switching::kMean, Start(), robot_, 10);
  EXPECT_GT((aware.mean - mean_based.mean).norm(), kMeaningfulShift);
  ExpectWider(aware, mean_based);
}

// ---- Switching variants ---------------------------------------------------------

TEST_F(EcutStepTest, NeverSwitchingIgnoresTheRobotEvenOnTopOfTheAgent) {
  const Eigen::Vector2d mean(0.3, -0.2);
  const Sigma2 s = Points(mean, 0.05 * Eigen::Matrix2d::Identity());
  AgentMoments on_top, far_away;
  int attentive = -1;
  EcutStep(ctx_, Switching::kNever, s, mean, kNoOthers, &on_top, &attentive, nullptr);
  EXPECT_EQ(attentive, 0);
  EcutStep(ctx_, Switching::kNever, s, Eigen::Vector2d(1e3, 1e3), kNoOthers, &far_away, nullptr,
           nullptr);
  EXPECT_EQ(on_top.mean, far_away.mean);
  EXPECT_EQ(on_top.cov, far_away.cov);
  // No robot term: every point moves with u_nom = (3, 0).
  EXPECT_LE((on_top.mean - (mean + kDt * model_.u_nominal)).cwiseAbs().maxCoeff(), kSameSumsTol);
  // Whereas per-sigma-point switching does react (all 5 points attentive).
  AgentMoments aware;
  EcutStep(ctx_, Switching::kPerSigmaPoint, s, mean, kNoOthers, &aware, &attentive, nullptr);
  EXPECT_EQ(attentive, kSigma2);
  EXPECT_NE(aware.cov, on_top.cov);
}

TEST_F(EcutStepTest, MeanSwitchingInsideAttendsForAllPoints) {
  const Eigen::Vector2d mean(0.0, 0.0);
  const Eigen::Matrix2d cov = (Eigen::Matrix2d() << 0.05, 0.01, 0.01, 0.08).finished();
  const Eigen::Vector2d robot(1.2, 0.4);  // 1.26 m from the mean
  AgentMoments moments;
  int attentive = -1;
  EcutStep(ctx_, Switching::kMean, Points(mean, cov), robot, kNoOthers, &moments, &attentive,
           nullptr);
  EXPECT_EQ(attentive, kSigma2);
  // Every point moves with the mean's (attentive) velocity: the cloud is
  // translated and gains the noise of that velocity.
  int mode = -1;
  const Eigen::Vector2d v = DeterministicVelocity(model_, mean, robot, obstacles_, kNoOthers, &mode);
  ASSERT_TRUE(model_.modes[mode].attentive);
  ASSERT_NE(v, model_.u_nominal);
  const Eigen::Matrix2d want_cov =
      cov + kDt * kDt * VelocityNoiseVariance(model_, v) * Eigen::Matrix2d::Identity();
  EXPECT_LE((moments.mean - (mean + kDt * v)).cwiseAbs().maxCoeff(), kSameSumsTol);
  EXPECT_LE((moments.cov - want_cov).cwiseAbs().maxCoeff(), kSameSumsTol);
}

TEST_F(EcutStepTest, DiagonalCovarianceDropsTheOffDiagonal) {
  const Sigma2 s =
      Points(Eigen::Vector2d(0.0, 0.0), (Eigen::Matrix2d() << 0.2, 0.1, 0.1, 0.3).finished());
  const Eigen::Vector2d robot(1.0, 0.5);
  AgentMoments full, diagonal;
  EcutStep(ctx_, Switching::kPerSigmaPoint, s, robot, kNoOthers, &full, nullptr, nullptr);
  ASSERT_GT(std::abs(full.cov(0, 1)), 1e-3);  // there is something to drop
  ctx_.diagonal_covariance = true;
  const Sigma2 next =
      EcutStep(ctx_, Switching::kPerSigmaPoint, s, robot, kNoOthers, &diagonal, nullptr, nullptr);
  EXPECT_EQ(diagonal.mean, full.mean);
  EXPECT_EQ(diagonal.cov(0, 0), full.cov(0, 0));
  EXPECT_EQ(diagonal.cov(1, 1), full.cov(1, 1));
  EXPECT_EQ(diagonal.cov(0, 1), 0.0);
  EXPECT_EQ(diagonal.cov(1, 0), 0.0);
  // The new sigma points come from the diagonal covariance: axis-aligned.
  EXPECT_EQ((next[1] - next[0]).y(), 0.0);
  EXPECT_EQ((next[2] - next[0]).x(), 0.0);
}

// ---- ParticleStep ----------------------------------------------------------------

TEST(ParticleStep, ZeroNoiseEqualsDeterministicVelocitySteps) {
  constexpr std::uint64_t kSeed = 0xec070002;
  std::cout << "[ seed ] ParticleStep.ZeroNoiseEqualsDeterministicVelocitySteps seed = " << kSeed
            << "\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);
  const AgentModelParams model = CaseOneModel();
  const std::vector<Circle> obstacles = {Circle{Eigen::Vector2d(1.5, 1.0), 1.0}};
  const PredictionContext ctx{&model, &obstacles, nullptr, ComputeUtWeights(2, UtParams{}), kDt,
                              false};
  const Eigen::Vector2d robot(0.5, 0.0);
  constexpr int kParticles = 50;
  constexpr int kSteps = 10;
  std::vector<Eigen::Vector2d> particles;
  for (int i = 0; i < kParticles; ++i) particles.push_back(RandomMatrix(rng, 2, 1));
  std::vector<Eigen::Vector2d> expected = particles;
  const std::vector<double> zeros(2 * kParticles, 0.0);
  for (int k = 0; k < kSteps; ++k) {
    ParticleStep(ctx, robot, kNoOthers, zeros.data(), &particles);
    for (Eigen::Vector2d& p : expected) {
      p += kDt * DeterministicVelocity(model, p, robot, obstacles, kNoOthers, nullptr);
    }
  }
  for (int i = 0; i < kParticles; ++i) EXPECT_EQ(particles[i], expected[i]) << "particle " << i;
}

TEST(ParticleStep, NoiseIsScaledByTheVelocityStandardDeviation) {
  const AgentModelParams model = CaseOneModel();
  const std::vector<Circle> no_obstacles;
  const PredictionContext ctx{&model, &no_obstacles, nullptr, ComputeUtWeights(2, UtParams{}), kDt,
                              false};
  const Eigen::Vector2d robot(1.0, 0.0);
  std::vector<Eigen::Vector2d> particles = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 3.0)};
  const std::vector<double> normals = {1.0, -2.0, 0.5, 0.25};  // (x, y) per particle
  std::vector<Eigen::Vector2d> expected;
  for (size_t k = 0; k < particles.size(); ++k) {
    const Eigen::Vector2d v =
        DeterministicVelocity(model, particles[k], robot, no_obstacles, kNoOthers, nullptr);
    const double sd = std::sqrt(VelocityNoiseVariance(model, v));
    expected.push_back(particles[k] +
                       kDt * (v + sd * Eigen::Vector2d(normals[2 * k], normals[2 * k + 1])));
  }
  ParticleStep(ctx, robot, kNoOthers, normals.data(), &particles);
  for (size_t k = 0; k < particles.size(); ++k) {
    EXPECT_LE((particles[k] - expected[k]).cwiseAbs().maxCoeff(), kSameSumsTol) << "particle " << k;
  }
}

}  // namespace
}  // namespace sigmaplan
