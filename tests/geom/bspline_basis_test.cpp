#include "tactile/geom/bspline_basis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// The NURBS Book Ex. 2.3: p = 2, U = {0,0,0,1,2,3,4,4,5,5,5}, so n = 7.
const std::vector<double> kBookKnots = {0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};
constexpr int kBookDegree = 2;
constexpr int kBookN = 7;

// Uniform double in [lo, hi) from the raw 32-bit output of mt19937, which the standard
// fixes exactly (std::uniform_real_distribution is implementation-defined).
double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// A clamped knot vector of the given degree with `interior` random, non-uniform interior
// knots in (0, 3) (one of them doubled when there are at least 3).
std::vector<double> random_clamped_knots(int degree, int interior, std::mt19937& rng) {
  std::vector<double> inner;
  for (int i = 0; i < interior; ++i) inner.push_back(uniform(rng, 0.1, 2.9));
  std::sort(inner.begin(), inner.end());
  if (interior >= 3) inner[1] = inner[2];
  std::vector<double> knots(degree + 1, 0.0);
  knots.insert(knots.end(), inner.begin(), inner.end());
  knots.resize(knots.size() + degree + 1, 3.0);
  return knots;
}

TEST(FindSpan, BookExampleSpansIncludingRepeatedKnot) {
  EXPECT_EQ(find_span(kBookN, kBookDegree, 0.0, kBookKnots), 2);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 0.5, kBookKnots), 2);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 1.0, kBookKnots), 3);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 2.5, kBookKnots), 4);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 3.999, kBookKnots), 5);
  // U[6] == U[7] == 4: span 6 is empty, so u = 4 lands in span 7.
  EXPECT_EQ(find_span(kBookN, kBookDegree, 4.0, kBookKnots), 7);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 4.5, kBookKnots), 7);
}

TEST(FindSpan, LastKnotMapsToLastNonEmptySpan) {
  EXPECT_EQ(find_span(kBookN, kBookDegree, 5.0, kBookKnots), kBookN);
  // End knot of multiplicity p + 2: span n is empty, the last non-empty one is n - 1.
  const std::vector<double> U = {0, 0, 1, 1, 1};  // p = 1, n = 2, U[2] == U[3]
  EXPECT_EQ(find_span(2, 1, 1.0, U), 1);
}

TEST(FindSpan, ParametersOutsideTheRangeAreClamped) {
  EXPECT_EQ(find_span(kBookN, kBookDegree, -3.0, kBookKnots), 2);
  EXPECT_EQ(find_span(kBookN, kBookDegree, 7.0, kBookKnots), kBookN);
  EXPECT_EQ(find_span(kBookN, kBookDegree, INFINITY, kBookKnots), kBookN);
  EXPECT_EQ(find_span(kBookN, kBookDegree, NAN, kBookKnots), 2);  // terminates
}

TEST(FindSpan, MatchesLinearSearchOnRandomKnots) {
  std::mt19937 rng(7);
  for (int degree = 1; degree <= 5; ++degree) {
    const std::vector<double> U = random_clamped_knots(degree, 6, rng);
    const int n = static_cast<int>(U.size()) - degree - 2;
    for (int s = 0; s < 200; ++s) {
      const double u = uniform(rng, 0.0, 3.0);
      int expected = degree;
      while (!(U[expected] <= u && u < U[expected + 1])) ++expected;
      EXPECT_EQ(find_span(n, degree, u, U), expected) << "u = " << u;
    }
  }
}

TEST(BasisFunctions, BookExample23AtFiveHalves) {
  // Ex. 2.3: N_{2,2}(5/2) = 1/8, N_{3,2}(5/2) = 6/8, N_{4,2}(5/2) = 1/8.
  const int span = find_span(kBookN, kBookDegree, 2.5, kBookKnots);
  const std::vector<double> N = basis_functions(span, 2.5, kBookDegree, kBookKnots);
  ASSERT_EQ(N.size(), 3u);
  EXPECT_DOUBLE_EQ(N[0], 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(N[1], 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(N[2], 1.0 / 8.0);
}

TEST(BasisFunctions, PartitionOfUnityAndNonNegativeForDegreesOneToTen) {
  // Degrees above 7 exercise the heap fallback of the scratch arrays.
  std::mt19937 rng(11);
  for (int degree = 1; degree <= 10; ++degree) {
    const std::vector<double> U = random_clamped_knots(degree, 5, rng);
    const int n = static_cast<int>(U.size()) - degree - 2;
    for (int s = 0; s <= 100; ++s) {
      const double u = 3.0 * s / 100.0;  // includes both ends and knots nearby
      const std::vector<double> N = basis_functions(find_span(n, degree, u, U), u, degree, U);
      ASSERT_EQ(N.size(), static_cast<std::size_t>(degree + 1));
      double sum = 0.0;
      for (double value : N) {
        EXPECT_GE(value, 0.0) << "degree " << degree << ", u = " << u;
        sum += value;
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "degree " << degree << ", u = " << u;
    }
  }
}

TEST(BasisFunctionDerivatives, BookExampleFirstAndSecondDerivatives) {
  // On [2, 3]: N_{2,2} = (3-u)^2/2, N_{3,2} = ..., N_{4,2} = (u-2)^2/2, so at u = 5/2
  // N' = (-1/2, 0, 1/2) and N'' = (1, -2, 1); third derivatives vanish (p = 2).
  const int span = find_span(kBookN, kBookDegree, 2.5, kBookKnots);
  const auto ders = basis_function_derivatives(span, 2.5, kBookDegree, 3, kBookKnots);
  ASSERT_EQ(ders.size(), 4u);
  const std::vector<std::vector<double>> expected = {
      {1.0 / 8, 6.0 / 8, 1.0 / 8}, {-0.5, 0.0, 0.5}, {1.0, -2.0, 1.0}, {0.0, 0.0, 0.0}};
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(ders[k].size(), 3u);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(ders[k][j], expected[k][j], 1e-15) << k << "," << j;
  }
}

TEST(BasisFunctionDerivatives, RowZeroEqualsBasisFunctions) {
  std::mt19937 rng(3);
  for (int degree = 1; degree <= 9; ++degree) {
    const std::vector<double> U = random_clamped_knots(degree, 4, rng);
    const int n = static_cast<int>(U.size()) - degree - 2;
    const double u = uniform(rng, 0.0, 3.0);
    const int span = find_span(n, degree, u, U);
    const std::vector<double> N = basis_functions(span, u, degree, U);
    const auto ders = basis_function_derivatives(span, u, degree, 2, U);
    for (int j = 0; j <= degree; ++j) EXPECT_DOUBLE_EQ(ders[0][j], N[j]);
  }
}

TEST(BasisFunctionDerivatives, MatchCentralDifferencesAndSumToZero) {
  // k-th derivative vs central difference of the (k-1)-th, on the same polynomial piece
  // (same span), for every k up to p; rows above p are exactly zero.
  constexpr double kStep = 1e-6;
  std::mt19937 rng(5);
  for (int degree = 1; degree <= 9; ++degree) {
    const std::vector<double> U = random_clamped_knots(degree, 5, rng);
    const int n = static_cast<int>(U.size()) - degree - 2;
    for (int s = 0; s < 20; ++s) {
      const double u = uniform(rng, 0.0, 3.0);
      const int span = find_span(n, degree, u, U);
      const int d = degree + 1;
      const auto ders = basis_function_derivatives(span, u, degree, d, U);
      const auto plus = basis_function_derivatives(span, u + kStep, degree, d, U);
      const auto minus = basis_function_derivatives(span, u - kStep, degree, d, U);
      for (int k = 1; k <= degree; ++k) {
        double sum = 0.0;
        double scale = 1.0;
        for (int j = 0; j <= degree; ++j) scale = std::max(scale, std::abs(ders[k][j]));
        for (int j = 0; j <= degree; ++j) {
          const double numeric = (plus[k - 1][j] - minus[k - 1][j]) / (2 * kStep);
          EXPECT_NEAR(ders[k][j], numeric, 1e-6 * scale)
              << "degree " << degree << ", k " << k << ", j " << j << ", u " << u;
          sum += ders[k][j];
        }
        EXPECT_NEAR(sum, 0.0, 1e-11 * scale) << "degree " << degree << ", k " << k;
      }
      for (int j = 0; j <= degree; ++j) EXPECT_EQ(ders[d][j], 0.0);
    }
  }
}

TEST(BasisFunctions, InconsistentArgumentsThrow) {
  EXPECT_THROW(find_span(kBookN, kBookDegree, 1.0, {0, 0, 1, 1}), Error);
  EXPECT_THROW(find_span(1, 1, 0.0, {0, 0, 0, 0}), Error);                // empty range
  EXPECT_THROW(basis_functions(1, 0.5, kBookDegree, kBookKnots), Error);  // span < p
  EXPECT_THROW(basis_functions(9, 0.5, kBookDegree, kBookKnots), Error);  // past the end
  EXPECT_THROW(basis_function_derivatives(4, 2.5, kBookDegree, -1, kBookKnots), Error);
}

}  // namespace
}  // namespace tactile::geom
