#pragma once
// Kahan–Babuška (Neumaier) compensated summation. Its error does not grow with the number of
// terms (about one rounding of the result), which is what lets the mass invariant be checked at a
// relative 1e-12 however many particles there are (outcome_invariants.hpp).
#include <cmath>

namespace fourpop {

class CompensatedSum {
 public:
  void add(double value) {
    const double t = sum_ + value;
    if (std::abs(sum_) >= std::abs(value)) {
      compensation_ += (sum_ - t) + value;
    } else {
      compensation_ += (value - t) + sum_;
    }
    sum_ = t;
  }
  CompensatedSum& operator+=(double value) {
    add(value);
    return *this;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0;
  double compensation_ = 0;
};

}  // namespace fourpop
