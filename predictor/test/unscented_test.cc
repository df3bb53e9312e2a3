// Tests of the sigma points and covariance repair (docs/ALGORITHM.md §2).
#include "predictor/unscented.h"

#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "predictor/test/random_matrices.h"

namespace sigmaplan {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A weight sum is 2n+1 <= 13 terms; with |mean0| as large as ~1e6 (alpha =
// 1e-3) cancellation leaves ~13 ulp of the largest term, so 64 ulp of the sum
// of absolute values is a safe roundoff bound that still catches a wrong
// formula (which misses by O(1)).
constexpr double kWeightSumUlps = 64.0;

// Sigma points through an affine map reproduce the mean and covariance
// exactly in exact arithmetic; what is left is roundoff of a Cholesky factor
// and sums of 2n+1 <= 11 terms on O(1..10) numbers (~1e-15 relative), so
// 1e-12 relative (the brief's figure) leaves a thousandfold headroom.
constexpr double kLinearRelTol = 1e-12;

// RobustCholesky searches the jitter in decades starting at 1e-12 of the
// scale (largest |diagonal|), so the accepted jitter is below ten times
// max(|lambda_min|, 1e-12 scale); RobustCholesky2 shifts by exactly
// 1e-12 scale - lambda_min. Either way L L' - Sigma = jitter * I with jitter
// below JitterBound(); a further 1e-14 scale covers the roundoff of L L'.
double JitterBound(double lambda_min, double scale) {
  constexpr double kDecade = 10.0;            // search step of RobustCholesky
  constexpr double kRelativeStart = 1e-12;     // first jitter, relative to the scale
  constexpr double kProductRoundoff = 1e-14;   // roundoff of L L', relative to the scale
  return kDecade * (std::abs(lambda_min) + kRelativeStart * scale) + kProductRoundoff * scale;
}

// A PD input must be reproduced by L L' to roundoff: 1e-14 relative is ~50 ulp.
constexpr double kPdFactorTol = 1e-14;

using testing::RandomCovariance;
using testing::RandomMatrix;

double MaxAbsDiagonal(const Eigen::MatrixXd& m) { return m.diagonal().cwiseAbs().maxCoeff(); }

// ---- Weights ------------------------------------------------------------------

TEST(UtWeights, MeanWeightsSumToOne) {
  const std::vector<UtParams> variants = {
      {1.0, 0.0, 1.0},   // docs/ALGORITHM.md §2 defaults
      {0.5, 2.0, 0.0},   // Wan & van der Merwe style, Gaussian beta
      {1e-3, 2.0, 0.0},  // a tiny alpha: large negative centre weight
      {1.0, 0.0, 0.0},   // kappa = 0
  };
  for (int n = 1; n <= 6; ++n) {
    std::vector<UtParams> all = variants;
    all.push_back({1.0, 0.0, 3.0 - n});  // Julier's n + kappa = 3 heuristic
    for (const UtParams& p : all) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", alpha = " + std::to_string(p.alpha) +
                   ", beta = " + std::to_string(p.beta) + ", kappa = " + std::to_string(p.kappa));
      const UtWeights w = ComputeUtWeights(n, p);
      const double sum = w.mean0 + 2 * n * w.other;
      const double magnitude = std::abs(w.mean0) + 2 * n * std::abs(w.other);
      EXPECT_NEAR(sum, 1.0, kWeightSumUlps * kEps * magnitude);
      // spread^2 = n + lambda and other = 1 / (2 (n + lambda)).
      EXPECT_NEAR(w.other * 2.0 * w.spread * w.spread, 1.0, kWeightSumUlps * kEps);
      // Covariance centre weight: mean0 + (1 - alpha^2 + beta) (Julier's scaled UT).
      EXPECT_NEAR(w.cov0 - w.mean0, 1.0 - p.alpha * p.alpha + p.beta,
                  kWeightSumUlps * kEps * magnitude);
    }
  }
}

TEST(UtWeights, SpecValuesForTwoDimensions) {
  // docs/ALGORITHM.md §2: alpha 1, beta 0, kappa 1, n = 2: lambda = 1,
  // w_0 = 1/3, w_i = 1/6, spread sqrt(n + lambda) = sqrt(3), the same weights
  // for mean and covariance.
  constexpr double kTol = 4 * kEps;  // a few ulp: each value is one or two flops
  const UtWeights w = ComputeUtWeights(2, UtParams{});
  EXPECT_NEAR(w.spread * w.spread - 2.0, 1.0, kTol);  // lambda
  EXPECT_NEAR(w.mean0, 1.0 / 3.0, kTol);
  EXPECT_NEAR(w.cov0, 1.0 / 3.0, kTol);
  EXPECT_NEAR(w.other, 1.0 / 6.0, kTol);
  EXPECT_NEAR(w.spread, std::sqrt(3.0), kTol);
}

TEST(UtWeights, ThrowsWhenNPlusLambdaIsNotPositive) {
  // n + lambda = alpha^2 (n + kappa).
  EXPECT_THROW(ComputeUtWeights(2, UtParams{1.0, 0.0, -2.0}), std::invalid_argument);  // = 0
  EXPECT_THROW(ComputeUtWeights(2, UtParams{1.0, 0.0, -3.0}), std::invalid_argument);  // < 0
  EXPECT_THROW(ComputeUtWeights(3, UtParams{0.0, 0.0, 1.0}), std::invalid_argument);   // alpha 0
  EXPECT_THROW(ComputeUtWeights(0, UtParams{}), std::invalid_argument);               // no state
  EXPECT_NO_THROW(ComputeUtWeights(2, UtParams{1.0, 0.0, -1.5}));                    // = 0.5
}

// ---- Exactness through affine maps -----------------------------------------------

TEST(SigmaPoints, AffineMapsAreExact) {
  constexpr std::uint64_t kSeed = 0x5157a001;
  std::cout << "[ seed ] SigmaPoints.AffineMapsAreExact seed = " << kSeed << "\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);
  constexpr int kTrials = 20;
  for (const UtParams& p : {UtParams{}, UtParams{0.5, 2.0, 0.0}}) {
    for (int n : {2, 3, 5}) {
      const UtWeights w = ComputeUtWeights(n, p);
      for (int trial = 0; trial < kTrials; ++trial) {
        SCOPED_TRACE("alpha = " + std::to_string(p.alpha) + ", n = " + std::to_string(n) +
                     ", trial " + std::to_string(trial));
        const Eigen::VectorXd mu = 3.0 * RandomMatrix(rng, n, 1);
        const Eigen::MatrixXd sigma = RandomCovariance(rng, n);
        const Eigen::MatrixXd a = RandomMatrix(rng, n, n);
        const Eigen::VectorXd b = RandomMatrix(rng, n, 1);
        RepairStats stats;
        const Eigen::MatrixXd x = SigmaPoints(mu, sigma, w, &stats);
        ASSERT_EQ(x.rows(), n);
        ASSERT_EQ(x.cols(), 2 * n + 1);
        const Eigen::MatrixXd y = (a * x).colwise() + b;
        Eigen::VectorXd y_mean;
        Eigen::MatrixXd y_cov;
        SigmaMoments(y, w, &y_mean, &y_cov);
        const Eigen::VectorXd want_mean = a * mu + b;
        const Eigen::MatrixXd want_cov = a * sigma * a.transpose();
        EXPECT_LE((y_mean - want_mean).norm(), kLinearRelTol * want_mean.norm());
        EXPECT_LE((y_cov - want_cov).norm(), kLinearRelTol * want_cov.norm());
        EXPECT_EQ(stats.jittered, 0);
        EXPECT_EQ(stats.non_finite, 0);
      }
    }
  }
}

TEST(SigmaPoints2, EqualsTheGeneralVersion) {
  constexpr std::uint64_t kSeed = 0x5157a002;
  std::cout << "[ seed ] SigmaPoints2.EqualsTheGeneralVersion seed = " << kSeed << "\n";
  SCOPED_TRACE("seed = " + std::to_string(kSeed));
  std::mt19937_64 rng(kSeed);
  const UtWeights w = ComputeUtWeights(2, UtParams{});
  constexpr int kTrials = 50;
  for (int trial = 0; trial < kTrials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Eigen::Vector2d mu = 3.0 * RandomMatrix(rng, 2, 1);
    const Eigen::Matrix2d sigma = RandomCovariance(rng, 2);
    const Eigen::MatrixXd general = SigmaPoints(mu, sigma, w, nullptr);
    const Sigma2 fixed = SigmaPoints2(mu, sigma, w, nullptr);
    // Both are mu +- spread * (column of the unique lower Cholesky factor), in
    // the same order.
    const double scale = mu.norm() + w.spread * std::sqrt(sigma.trace());
    for (int i = 0; i < kSigma2; ++i) {
      EXPECT_LE((fixed[i] - general.col(i)).norm(), kLinearRelTol * scale) << "point " << i;
    }
  }
}

TEST(SigmaMoments, HandComputedOneDimensionalExample) {
  // n = 1, alpha 1, kappa 1: lambda = 1, mean0 = 1/2, other = 1/4; beta = 2
  // gives cov0 = 1/2 + 2 = 5/2. Points (0, 1, 3), deliberately not a
  // symmetric sigma set, so that the centre point's covariance weight matters:
  //   mean = 0/2 + 1/4 + 3/4 = 1,
  //   var  = 5/2 (0 - 1)^2 + 1/4 (1 - 1)^2 + 1/4 (3 - 1)^2 = 7/2.
  constexpr double kTol = 8 * kEps;  // a handful of flops on small integers
  const UtWeights w = ComputeUtWeights(1, UtParams{1.0, 2.0, 1.0});
  const Eigen::RowVector3d points(0.0, 1.0, 3.0);
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  SigmaMoments(points, w, &mean, &cov);
  ASSERT_EQ(mean.size(), 1);
  EXPECT_NEAR(mean(0), 1.0, kTol);
  EXPECT_NEAR(cov(0, 0), 3.5, kTol);
}

// ---- Cholesky repair ----------------------------------------------------------------

// Checks a repaired factor of `cov`, whose smallest eigenvalue (known by
// construction) is `lambda_min`: finite, lower triangular, L L' = cov + (small)
// jitter, one jitter counted.
void ExpectJitteredFactor(const Eigen::MatrixXd& cov, double lambda_min, const Eigen::MatrixXd& l,
                          const RepairStats& stats) {
  ASSERT_TRUE(l.allFinite()) << l;
  EXPECT_TRUE(l.isLowerTriangular());
  const double bound = JitterBound(lambda_min, MaxAbsDiagonal(cov));
  const Eigen::MatrixXd residual = l * l.transpose() - cov;
  EXPECT_LE(residual.cwiseAbs().maxCoeff(), bound) << "L L' - cov =\n" << residual;
  EXPECT_EQ(stats.jittered, 1);
  EXPECT_EQ(stats.non_finite, 0);
}

// Rank one, eigenvalues 2 and 0: the LLT of [[1,1],[1,1]] meets a zero pivot.
const Eigen::Matrix2d kRankOne = (Eigen::Matrix2d() << 1.0, 1.0, 1.0, 1.0).finished();
constexpr double kRankOneMinEigenvalue = 0.0;
// Eigenvalues 2 + 1e-9 and -1e-9 (1 +- (1 + 1e-9)): indefinite by a
// roundoff-sized amount, as an accumulated covariance can be.
const Eigen::Matrix2d kSlightlyIndefinite =
    (Eigen::Matrix2d() << 1.0, 1.0 + 1e-9, 1.0 + 1e-9, 1.0).finished();
constexpr double kSlightlyIndefiniteMinEigenvalue = -1e-9;

TEST(RobustCholesky, RepairsARankOneCovariance) {
  RepairStats stats;
  ExpectJitteredFactor(kRankOne, kRankOneMinEigenvalue, RobustCholesky(kRankOne, &stats), stats);
}

TEST(RobustCholesky, RepairsASlightlyIndefiniteCovariance) {
  RepairStats stats;
  ExpectJitteredFactor(kSlightlyIndefinite, kSlightlyIndefiniteMinEigenvalue,
                       RobustCholesky(kSlightlyIndefinite, &stats), stats);
  // A 3-D one, eigenvalues (2, 1, -1e-8), rotated so that no diagonal entry
  // gives the negative direction away.
  constexpr double kMinEigenvalue3 = -1e-8;
  const Eigen::Matrix3d q =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized())).toRotationMatrix();
  const Eigen::Matrix3d cov3 =
      q * Eigen::Vector3d(2.0, 1.0, kMinEigenvalue3).asDiagonal() * q.transpose();
  RepairStats stats3;
  ExpectJitteredFactor(cov3, kMinEigenvalue3, RobustCholesky(cov3, &stats3), stats3);
}

TEST(RobustCholesky2, RepairsRankOneAndSlightlyIndefiniteCovariances) {
  RepairStats stats;
  ExpectJitteredFactor(kRankOne, kRankOneMinEigenvalue, RobustCholesky2(kRankOne, &stats), stats);
  RepairStats stats_indefinite;
  ExpectJitteredFactor(kSlightlyIndefinite, kSlightlyIndefiniteMinEigenvalue,
                       RobustCholesky2(kSlightlyIndefinite, &stats_indefinite), stats_indefinite);
}

TEST(RobustCholesky, NonFiniteInputGivesAFiniteFactorAndIsCounted) {
  for (const double bad : {kNan, kInf, -kInf}) {
    SCOPED_TRACE("bad entry " + std::to_string(bad));
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
    cov(0, 1) = bad;
    RepairStats stats;
    EXPECT_TRUE(RobustCholesky(cov, &stats).allFinite());
    EXPECT_EQ(stats.non_finite, 1);
    EXPECT_EQ(stats.jittered, 0);
    RepairStats stats2;
    EXPECT_TRUE(RobustCholesky2(cov, &stats2).allFinite());
    EXPECT_EQ(stats2.non_finite, 1);
    EXPECT_EQ(stats2.jittered, 0);
  }
  RepairStats stats3;
  Eigen::Matrix3d cov3 = Eigen::Matrix3d::Identity();
  cov3(2, 2) = kNan;
  EXPECT_TRUE(RobustCholesky(cov3, &stats3).allFinite());
  EXPECT_EQ(stats3.non_finite, 1);
}

TEST(RobustCholesky, PositiveDefiniteInputIsNotJittered) {
  const Eigen::Matrix2d cov = (Eigen::Matrix2d() << 2.0, 0.5, 0.5, 1.0).finished();
  RepairStats stats;
  const Eigen::MatrixXd l = RobustCholesky(cov, &stats);
  const Eigen::Matrix2d l2 = RobustCholesky2(cov, &stats);
  EXPECT_EQ(stats.jittered, 0);
  EXPECT_EQ(stats.non_finite, 0);
  EXPECT_LE((l * l.transpose() - cov).cwiseAbs().maxCoeff(), kPdFactorTol * 2.0);
  EXPECT_LE((l2 * l2.transpose() - cov).cwiseAbs().maxCoeff(), kPdFactorTol * 2.0);
  // Hand values: l00 = sqrt(2), l10 = 0.5 / sqrt(2), l11 = sqrt(1 - 1/8).
  EXPECT_NEAR(l2(0, 0), std::sqrt(2.0), kPdFactorTol);
  EXPECT_NEAR(l2(1, 0), 0.5 / std::sqrt(2.0), kPdFactorTol);
  EXPECT_NEAR(l2(1, 1), std::sqrt(0.875), kPdFactorTol);
  EXPECT_EQ(l2(0, 1), 0.0);
}

TEST(RobustCholesky, SymmetrisesTheInput) {
  // An asymmetric input is treated as its symmetric part (docs/ALGORITHM.md §2).
  const Eigen::Matrix2d cov = (Eigen::Matrix2d() << 2.0, 0.4, 0.6, 1.0).finished();
  const Eigen::Matrix2d sym = 0.5 * (cov + cov.transpose());
  const Eigen::MatrixXd l = RobustCholesky(cov, nullptr);
  const Eigen::Matrix2d l2 = RobustCholesky2(cov, nullptr);
  EXPECT_LE((l * l.transpose() - sym).cwiseAbs().maxCoeff(), kPdFactorTol * 2.0);
  EXPECT_LE((l2 * l2.transpose() - sym).cwiseAbs().maxCoeff(), kPdFactorTol * 2.0);
}

TEST(SigmaPoints, SingularOrZeroCovarianceGivesFinitePoints) {
  const UtWeights w = ComputeUtWeights(2, UtParams{});
  const Eigen::Vector2d mu(0.5, -1.0);
  for (const Eigen::Matrix2d& cov :
       {kRankOne, kSlightlyIndefinite, Eigen::Matrix2d::Zero().eval(),
        (Eigen::Matrix2d() << 0.0, 0.0, 0.0, 1.0).finished()}) {
    SCOPED_TRACE(::testing::PrintToString(cov));
    RepairStats stats;
    EXPECT_TRUE(SigmaPoints(mu, cov, w, &stats).allFinite());
    for (const Eigen::Vector2d& s : SigmaPoints2(mu, cov, w, &stats)) {
      EXPECT_TRUE(s.allFinite()) << s.transpose();
    }
    EXPECT_EQ(stats.jittered, 2);  // one per call
  }
}

}  // namespace
}  // namespace sigmaplan
