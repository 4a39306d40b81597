#pragma once
// B-spline basis functions (The NURBS Book, Piegl & Tiller, 2nd ed., Ch. 2).
// Knot vector U = {u_0 .. u_m}, degree p, n + 1 = m - p control points.
#include <vector>

namespace tactile::geom {

// A2.1 FindSpan: the index i with U[i] <= u < U[i+1], p <= i <= n; u == U[n+1] maps to
// the last non-empty span (i = n). u is clamped to [U[p], U[n+1]].
int find_span(int n, int p, double u, const std::vector<double>& U);

// A2.2 BasisFuns: the p + 1 non-zero basis functions N_{span-p..span, p}(u).
std::vector<double> basis_functions(int span, double u, int p, const std::vector<double>& U);

// A2.3 DersBasisFuns: ders[k][j] = k-th derivative of N_{span-p+j, p} at u, k = 0..d
// (derivatives above p are zero).
std::vector<std::vector<double>> basis_function_derivatives(int span, double u, int p, int d,
                                                            const std::vector<double>& U);

}  // namespace tactile::geom
