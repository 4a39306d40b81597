#pragma once
// B-spline basis functions (The NURBS Book, Piegl & Tiller, 2nd ed., Ch. 2).
// Knot vector U = {u_0 .. u_m}, degree p, n + 1 = m - p control points.
// These allocate their results; NurbsCurve / NurbsSurface use allocation-free versions of
// the same algorithms internally.
#include <vector>

namespace tactile::geom {

// A2.1 FindSpan: the index i with U[i] <= u < U[i+1], p <= i <= n; u == U[n+1] maps to
// the last non-empty span (i = n for a clamped knot vector). u is clamped to
// [U[p], U[n+1]]; NaN gives the first non-empty span. Binary search, O(log n).
// Throws tactile::Error when U.size() < n + p + 2, n < p, p < 0 or U[p] >= U[n+1].
int find_span(int n, int p, double u, const std::vector<double>& U);

// A2.2 BasisFuns: the p + 1 non-zero basis functions N_{span-p..span, p}(u), result[j] =
// N_{span-p+j, p}(u). Non-negative with sum 1 for u inside the span (outside it, the
// polynomial piece of that span is extrapolated). Throws tactile::Error when span < p or
// span + p >= U.size().
std::vector<double> basis_functions(int span, double u, int p, const std::vector<double>& U);

// A2.3 DersBasisFuns: ders[k][j] = k-th derivative of N_{span-p+j, p} at u, k = 0..d
// (derivatives above p are zero); d + 1 rows of p + 1 values, row 0 = basis_functions.
// Units: 1 / (parameter unit)^k. Throws tactile::Error on the span errors above or d < 0.
std::vector<std::vector<double>> basis_function_derivatives(int span, double u, int p, int d,
                                                            const std::vector<double>& U);

}  // namespace tactile::geom
