#include "beeview/core/monotone_cubic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace beeview {

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y, Extrema extrema)
    : x_(std::move(x)), y_(std::move(y)) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n) throw std::invalid_argument("MonotoneCubic: needs >= 2 points");
  for (std::size_t k = 1; k < n; ++k)
    if (!(x_[k] > x_[k - 1])) throw std::invalid_argument("MonotoneCubic: x must increase strictly");

  std::vector<double> secant(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) secant[k] = (y_[k + 1] - y_[k]) / (x_[k + 1] - x_[k]);

  // Initial slopes: one-sided at the ends, mean of the adjacent secants inside.
  m_.resize(n);
  m_[0] = secant[0];
  m_[n - 1] = secant[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k) m_[k] = (secant[k - 1] + secant[k]) / 2;
  if (extrema == Extrema::Flat)
    for (std::size_t k = 1; k + 1 < n; ++k)
      if (!(secant[k - 1] * secant[k] > 0)) m_[k] = 0.0;

  // Serial pass from left to right: each interval may change the slope that
  // the next interval then sees (R's order).
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double s = secant[k];
    if (s == 0.0) {
      m_[k] = m_[k + 1] = 0.0;
      continue;
    }
    const double alpha = m_[k] / s;
    const double beta = m_[k + 1] / s;
    const double a2b3 = 2 * alpha + beta - 3;
    const double ab23 = alpha + 2 * beta - 3;
    if (a2b3 > 0 && ab23 > 0 && alpha * (a2b3 + ab23) < a2b3 * a2b3) {
      // (alpha, beta) lies outside the monotonicity region: pull it back onto
      // the circle of radius 3 (alpha² + beta² > 9 here, so no division by 0).
      const double tau_s = 3 * s / std::sqrt(alpha * alpha + beta * beta);
      m_[k] = tau_s * alpha;
      m_[k + 1] = tau_s * beta;
      rescaled_.push_back(static_cast<int>(k));
    }
  }
}

int MonotoneCubic::interval(double x, bool from_left) const {
  const int n = static_cast<int>(x_.size());
  // Index i with x_i <= x < x_{i+1} (from_left: x_i < x <= x_{i+1}), clamped to [0, n-2].
  auto it = from_left ? std::lower_bound(x_.begin(), x_.end(), x)
                      : std::upper_bound(x_.begin(), x_.end(), x);
  int i = static_cast<int>(it - x_.begin()) - 1;
  return std::clamp(i, 0, n - 2);
}

double MonotoneCubic::evaluate(double x) const {
  if (std::isnan(x)) return x;
  const std::size_t n = x_.size();
  if (x < x_[0]) return y_[0] + m_[0] * (x - x_[0]);
  if (x > x_[n - 1]) return y_[n - 1] + m_[n - 1] * (x - x_[n - 1]);
  const int i = interval(x, false);
  const double h = x_[i + 1] - x_[i];
  const double t = (x - x_[i]) / h;
  // Cubic Hermite basis, factored as t²(3 - 2t), t(t - 1)², t²(t - 1).
  const double t1 = t - 1;
  const double h01 = t * t * (3 - 2 * t);
  const double h00 = 1 - h01;
  const double h10 = t * t1 * t1;
  const double h11 = t * t1 * t;
  return h00 * y_[i] + h10 * h * m_[i] + h01 * y_[i + 1] + h11 * h * m_[i + 1];
}

double MonotoneCubic::derivative(double x, bool from_left) const {
  if (std::isnan(x)) return x;
  const std::size_t n = x_.size();
  if (x < x_[0] || (x == x_[0] && from_left)) return m_[0];
  if (x > x_[n - 1] || (x == x_[n - 1] && !from_left)) return m_[n - 1];
  const int i = interval(x, from_left);
  const double h = x_[i + 1] - x_[i];
  const double t = (x - x_[i]) / h;
  const double t2 = t * t;
  // d/dx of the basis: (1/h) d/dt.
  const double d00 = (6 * t2 - 6 * t) / h;
  const double d10 = 3 * t2 - 4 * t + 1;
  const double d01 = (-6 * t2 + 6 * t) / h;
  const double d11 = 3 * t2 - 2 * t;
  return d00 * y_[i] + d10 * m_[i] + d01 * y_[i + 1] + d11 * m_[i + 1];
}

}  // namespace beeview
