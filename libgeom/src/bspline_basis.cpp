#include "tactile/geom/bspline_basis.hpp"

#include <algorithm>
#include <string>

#include "bspline_kernels.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace detail {

int find_span(int n, int p, double u, const double* U) {
  if (u >= U[n + 1]) {
    // The end of the range belongs to the last span that is not empty (A2.1's special
    // case); walking down also covers an end knot of multiplicity above p + 1.
    int span = n;
    while (span > p && U[span] >= U[span + 1]) --span;
    return span;
  }
  if (!(u > U[p])) u = U[p];  // below the range, or NaN: the first non-empty span
  // Binary search keeping U[low] <= u < U[high]; ends with high == low + 1.
  int low = p;
  int high = n + 1;
  while (high - low > 1) {
    const int mid = low + (high - low) / 2;
    if (u < U[mid]) {
      high = mid;
    } else {
      low = mid;
    }
  }
  return low;
}

void basis_functions(int span, double u, int p, const double* U, double* N) {
  // left[j] = u - U[span+1-j], right[j] = U[span+j] - u (The NURBS Book Eq. 2.5 in the
  // triangular form of A2.2, which never divides by a zero-length knot interval).
  ScratchArray<double, kInlineBasisCount> left(p + 1);
  ScratchArray<double, kInlineBasisCount> right(p + 1);
  N[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
}

void basis_functions_and_first_derivatives(int span, double u, int p, const double* U, double* N,
                                           double* dN) {
  ScratchArray<double, kInlineBasisCount> left(p + 1);
  ScratchArray<double, kInlineBasisCount> right(p + 1);
  // A2.2 up to degree p - 1: N[r] = N_{span-p+1+r, p-1}(u).
  N[0] = 1.0;
  for (int j = 1; j < p; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
  // The last step, degree p: quotient_r = N_{i,p-1} / (U[i+p] - U[i]) with
  // i = span-p+1+r, so N'_{span-p+r, p} = p (quotient_{r-1} - quotient_r), with the
  // quotients outside 0..p-1 zero (their basis functions vanish on this span).
  left[p] = u - U[span + 1 - p];
  right[p] = U[span + p] - u;
  double saved = 0.0;
  double previous_quotient = 0.0;
  for (int r = 0; r < p; ++r) {
    const double quotient = N[r] / (right[r + 1] + left[p - r]);
    N[r] = saved + right[r + 1] * quotient;
    saved = left[p - r] * quotient;
    dN[r] = p * (previous_quotient - quotient);
    previous_quotient = quotient;
  }
  N[p] = saved;
  dN[p] = p * previous_quotient;
}

void basis_function_derivatives(int span, double u, int p, int d, const double* U, double* ders) {
  const int width = p + 1;
  // ndu(r, j), r <= j: N_{span-j+r, j}(u), the basis functions of every degree j <= p;
  // ndu(j, r), r < j: the knot difference U[span+r+1] - U[span+1-j+r] divided by (A2.3).
  ScratchArray<double, kInlineBasisTable> ndu(static_cast<std::size_t>(width) * width);
  ScratchArray<double, kInlineBasisCount> left(width);
  ScratchArray<double, kInlineBasisCount> right(width);
  auto at = [width](int row, int col) { return static_cast<std::size_t>(row) * width + col; };

  ndu[at(0, 0)] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[at(j, r)] = right[r + 1] + left[j - r];
      const double temp = ndu[at(r, j - 1)] / ndu[at(j, r)];
      ndu[at(r, j)] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[at(j, j)] = saved;
  }
  for (int j = 0; j <= p; ++j) ders[j] = ndu[at(j, p)];

  const int highest = std::min(d, p);
  // a(s, j): the coefficients a_{k,j} of Eq. 2.10, two rows used alternately.
  ScratchArray<double, 2 * kInlineBasisCount> a(2 * static_cast<std::size_t>(width));
  for (int r = 0; r <= p; ++r) {
    int s1 = 0;
    int s2 = 1;
    a[at(0, 0)] = 1.0;
    for (int k = 1; k <= highest; ++k) {
      double der = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k) {
        a[at(s2, 0)] = a[at(s1, 0)] / ndu[at(pk + 1, rk)];
        der = a[at(s2, 0)] * ndu[at(rk, pk)];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[at(s2, j)] = (a[at(s1, j)] - a[at(s1, j - 1)]) / ndu[at(pk + 1, rk + j)];
        der += a[at(s2, j)] * ndu[at(rk + j, pk)];
      }
      if (r <= pk) {
        a[at(s2, k)] = -a[at(s1, k - 1)] / ndu[at(pk + 1, r)];
        der += a[at(s2, k)] * ndu[at(r, pk)];
      }
      ders[at(k, r)] = der;
      std::swap(s1, s2);
    }
  }
  // Multiply by p! / (p - k)! (Eq. 2.9).
  double factor = p;
  for (int k = 1; k <= highest; ++k) {
    for (int j = 0; j <= p; ++j) ders[at(k, j)] *= factor;
    factor *= p - k;
  }
  for (int k = highest + 1; k <= d; ++k) {
    for (int j = 0; j <= p; ++j) ders[at(k, j)] = 0.0;
  }
}

}  // namespace detail

namespace {

// The public functions are called by code outside libgeom, so a wrong call is reported
// instead of reading past the knot vector. These are programming errors: tactile::Error.
void check_span(int span, int p, const std::vector<double>& U) {
  if (p < 0 || span < p || static_cast<std::size_t>(span) + p >= U.size()) {
    throw Error("B-spline basis", "span " + std::to_string(span) + " of degree " +
                                      std::to_string(p) + " does not fit " +
                                      std::to_string(U.size()) + " knots");
  }
}

}  // namespace

int find_span(int n, int p, double u, const std::vector<double>& U) {
  if (p < 0 || n < p || U.size() < static_cast<std::size_t>(n) + p + 2) {
    throw Error("B-spline basis", "n = " + std::to_string(n) + ", p = " + std::to_string(p) +
                                      " needs " + std::to_string(n + p + 2) + " knots, got " +
                                      std::to_string(U.size()));
  }
  if (!(U[p] < U[n + 1])) throw Error("B-spline basis", "empty parameter range U[p] .. U[n+1]");
  return detail::find_span(n, p, u, U.data());
}

std::vector<double> basis_functions(int span, double u, int p, const std::vector<double>& U) {
  check_span(span, p, U);
  std::vector<double> N(p + 1);
  detail::basis_functions(span, u, p, U.data(), N.data());
  return N;
}

std::vector<std::vector<double>> basis_function_derivatives(int span, double u, int p, int d,
                                                            const std::vector<double>& U) {
  check_span(span, p, U);
  if (d < 0) throw Error("B-spline basis", "derivative order " + std::to_string(d) + " < 0");
  const std::size_t width = p + 1;
  std::vector<double> flat((d + 1) * width);
  detail::basis_function_derivatives(span, u, p, d, U.data(), flat.data());
  std::vector<std::vector<double>> ders(d + 1);
  for (int k = 0; k <= d; ++k) {
    ders[k].assign(flat.begin() + k * width, flat.begin() + (k + 1) * width);
  }
  return ders;
}

}  // namespace tactile::geom
