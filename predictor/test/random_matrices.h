// Seeded random matrices for the predictor tests.
#pragma once

#include <random>

#include <Eigen/Core>

namespace sigmaplan::testing {

inline Eigen::MatrixXd RandomMatrix(std::mt19937_64& rng, int rows, int cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = normal(rng);
  return m;
}

/// A random, reasonably conditioned SPD matrix: B B' + 0.1 I.
inline Eigen::MatrixXd RandomCovariance(std::mt19937_64& rng, int n) {
  const Eigen::MatrixXd b = RandomMatrix(rng, n, n);
  return b * b.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace sigmaplan::testing
