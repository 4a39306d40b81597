#pragma once
// Private helper of libeval: Neumaier's variant of Kahan summation. The running
// compensation also catches the case where the next term is larger than the sum, so sums
// over millions of values keep their digits.
#include <cmath>

namespace tactile::eval::detail {

class CompensatedSum {
 public:
  void add(double v) {
    const double t = sum_ + v;
    compensation_ += std::abs(sum_) >= std::abs(v) ? (sum_ - t) + v : (v - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

}  // namespace tactile::eval::detail
