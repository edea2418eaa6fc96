// beeview core: the monotone cubic Hermite interpolant of Fritsch & Carlson
// (1980), as R's splinefun(method = "monoH.FC") computes it. Used for the eye
// borders (eyemodel) and for flight paths between track fixes (geo).
#pragma once

#include <vector>

namespace beeview {

// Fritsch–Carlson monotone cubic Hermite interpolant, exactly as R's
// splinefun(x, y, method = "monoH.FC"):
//  1. secants S_k = (y_{k+1} - y_k) / (x_{k+1} - x_k);
//  2. initial knot slopes m_0 = S_0, m_{n-1} = S_{n-2}, interior
//     m_k = (S_{k-1} + S_k) / 2 (no zeroing at local extrema, unlike the
//     textbook algorithm: R's spline can overshoot there);
//  3. for each interval k in increasing order: if S_k == 0, m_k = m_{k+1} = 0;
//     else with a = m_k / S_k, b = m_{k+1} / S_k, if 2a+b-3 > 0, a+2b-3 > 0 and
//     a(2a+b-3 + a+2b-3) < (2a+b-3)^2, both slopes are scaled by 3/sqrt(a²+b²);
//  4. cubic Hermite evaluation per interval; linear extrapolation with the end
//     slopes outside [x_0, x_{n-1}] (see evaluate()).
// Extrema::Flat adds the textbook step between 2 and 3: m_k = 0 where S_{k-1}
// and S_k differ in sign or one is 0, so that every interval stays within its
// two knot values (no overshoot at local extrema; used for flight paths).
class MonotoneCubic {
 public:
  enum class Extrema {
    AsR,   // R's splinefun: may overshoot next to a local extremum of the data
    Flat,  // zero slope at local extrema: each piece is monotone between its knots
  };
  // x strictly increasing, same length as y, at least 2 points; throws
  // std::invalid_argument otherwise.
  MonotoneCubic(std::vector<double> x, std::vector<double> y, Extrema extrema = Extrema::AsR);

  // Value at x; outside the knot range linear extrapolation (as R does).
  double evaluate(double x) const;
  // First derivative at x. At a knot, `from_left` picks the interval that ends
  // there (true) or the one that starts there (false).
  double derivative(double x, bool from_left = false) const;
  // Final knot slopes m_k (after the monotonicity rescaling).
  const std::vector<double>& slopes() const { return m_; }
  // Indices k of intervals [x_k, x_{k+1}] whose slopes were rescaled in step 3.
  const std::vector<int>& rescaled_intervals() const { return rescaled_; }
  const std::vector<double>& knots() const { return x_; }

 private:
  int interval(double x, bool from_left) const;
  std::vector<double> x_, y_, m_;
  std::vector<int> rescaled_;
};

}  // namespace beeview
