#pragma once
// Allocation-free kernels behind bspline_basis.hpp (The NURBS Book A2.1-A2.3), shared by
// the public vector-returning functions and the NurbsCurve / NurbsSurface hot paths.
// Private to libgeom.
#include <array>
#include <cstddef>
#include <memory>

namespace tactile::geom::detail {

// Degrees up to this evaluate with stack scratch only; higher degrees use the heap.
// Why 7: the thesis' patches are degree 2 and fitted surfaces rarely exceed cubic, so the
// heap fallback is for completeness, while 8 x 8 doubles keep the stack frames small.
constexpr int kInlineDegree = 7;
constexpr std::size_t kInlineBasisCount = kInlineDegree + 1;                      // p + 1
constexpr std::size_t kInlineBasisTable = kInlineBasisCount * kInlineBasisCount;  // (p + 1)^2

// `size` elements of T, on the stack when size <= kInline, else on the heap. The inline
// storage is left uninitialised on purpose: every kernel writes before it reads. (A
// std::vector member for the fallback made the degree-2 basis three times slower than
// this unique_ptr: its constructor and destructor do not fold away.)
template <typename T, std::size_t kInline>
class ScratchArray {
 public:
  explicit ScratchArray(std::size_t size)
      : heap_(size > kInline ? new T[size] : nullptr),
        data_(heap_ ? heap_.get() : inline_.data()) {}
  ScratchArray(const ScratchArray&) = delete;
  ScratchArray& operator=(const ScratchArray&) = delete;

  T* data() { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  std::array<T, kInline> inline_;
  std::unique_ptr<T[]> heap_;
  T* data_;
};

// A parameter clamped to [lo, hi]; NaN passes through so that NaN in gives NaN out.
inline double clamp_parameter(double t, double lo, double hi) {
  return t < lo ? lo : (t > hi ? hi : t);
}

// Binomial coefficient C(n, k) for the rational quotient rules (Eq. 4.8, 4.20); exact in
// double for the small n used here.
inline double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// A2.1 on a raw knot array U[0 .. n + p + 1] with U[p] < U[n + 1]: the span index i,
// p <= i <= n, with U[i] <= u < U[i + 1]. u below the range (or NaN) gives the first
// non-empty span; u >= U[n + 1] gives the last non-empty span.
int find_span(int n, int p, double u, const double* U);

// A2.2: N[j] = N_{span-p+j, p}(u), j = 0..p. N must hold p + 1 values.
void basis_functions(int span, double u, int p, const double* U, double* N);

// A2.2 extended by one line of Eq. 2.7, N'_{i,p} = p (N_{i,p-1} / (U[i+p] - U[i])
// - N_{i+1,p-1} / (U[i+p+1] - U[i+1])), whose quotients A2.2 forms anyway in its last
// step: N[j] and dN[j] (values and first derivatives, j = 0..p) for about the cost of
// the values alone, where A2.3 would be several times slower. p >= 1.
void basis_functions_and_first_derivatives(int span, double u, int p, const double* U, double* N,
                                           double* dN);

// A2.3: ders[k * (p + 1) + j] = k-th derivative of N_{span-p+j, p} at u, k = 0..d, with
// rows k > p set to zero. ders must hold (d + 1) * (p + 1) values.
void basis_function_derivatives(int span, double u, int p, int d, const double* U, double* ders);

}  // namespace tactile::geom::detail
