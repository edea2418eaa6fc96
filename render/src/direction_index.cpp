#include "beeview/render/direction_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "beeview/input_error.h"

namespace beeview::render {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Chord length of a great-circle angle (angle clamped to [0, pi]).
double chord_of(double angle_rad) { return 2 * std::sin(std::clamp(angle_rad, 0.0, kPi) / 2); }
}  // namespace

double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

DirectionIndex::DirectionIndex(const std::vector<Eigen::Vector3d>& directions) {
  unit_.reserve(directions.size());
  for (const auto& d : directions) {
    const double n = d.norm();
    if (!std::isfinite(n) || !(n > 0)) throw InputError("", 0, "direction", "zero-length or non-finite direction");
    unit_.push_back(d / n);
  }
  // Cell size: about 1.5 times the mean spacing of N directions spread over
  // the whole sphere (eyes cover less of it, so a cell holds a few axes).
  const std::size_t n = unit_.size();
  if (n > 0) {
    const double spacing = std::sqrt(4 * kPi / static_cast<double>(n));
    g_ = std::clamp(static_cast<int>(std::ceil(2.0 / (1.5 * spacing))), 1, 64);
  }
  h_ = 2.0 / g_;
  const std::size_t cells = static_cast<std::size_t>(g_) * g_ * g_;
  start_.assign(cells + 1, 0);
  std::vector<std::uint32_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    cell_of(unit_[i], c);
    key[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(c[0]) * g_ + c[1]) * g_ + c[2]);
    ++start_[key[i] + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) start_[k + 1] += start_[k];
  order_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[key[i]]++] = static_cast<std::uint32_t>(i);
}

void DirectionIndex::cell_of(const Eigen::Vector3d& d, int c[3]) const {
  for (int k = 0; k < 3; ++k) {
    const double x = std::floor((d[k] + 1.0) / h_);
    c[k] = std::isfinite(x) ? std::clamp(static_cast<int>(x), 0, g_ - 1) : 0;
  }
}

template <class F>
void DirectionIndex::visit_shell(const int c[3], int r, F&& f) const {
  auto cell = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= g_ || j >= g_ || k >= g_) return;
    const std::size_t key = (static_cast<std::size_t>(i) * g_ + j) * g_ + k;
    for (std::uint32_t p = start_[key]; p < start_[key + 1]; ++p) f(order_[p]);
  };
  for (int di = -r; di <= r; ++di)
    for (int dj = -r; dj <= r; ++dj) {
      if (std::max(std::abs(di), std::abs(dj)) == r) {
        for (int dk = -r; dk <= r; ++dk) cell(c[0] + di, c[1] + dj, c[2] + dk);
      } else {
        cell(c[0] + di, c[1] + dj, c[2] - r);
        if (r > 0) cell(c[0] + di, c[1] + dj, c[2] + r);
      }
    }
}

long DirectionIndex::nearest(const Eigen::Vector3d& d, double max_angle_rad) const {
  if (unit_.empty() || !(max_angle_rad >= 0)) return -1;
  const double limit = chord_of(max_angle_rad);
  const double limit2 = limit * limit * (1 + 1e-12) + 1e-300;
  int c[3];
  cell_of(d, c);
  long best = -1;
  double best2 = std::numeric_limits<double>::infinity();
  for (int r = 0; r <= g_; ++r) {
    visit_shell(c, r, [&](std::uint32_t p) {
      const double d2 = (unit_[p] - d).squaredNorm();
      if (d2 < best2 || (d2 == best2 && static_cast<long>(p) < best)) best2 = d2, best = static_cast<long>(p);
    });
    // Directions in shells beyond r are at least r h away from d.
    const double reach = r * h_;
    if ((best >= 0 && best2 <= reach * reach) || reach > limit) break;
  }
  if (best < 0 || best2 > limit2) return -1;
  // Exact test in angle (the chord test above is only for the search).
  return angle_between_rad(unit_[best], d) <= max_angle_rad * (1 + 1e-12) ? best : -1;
}

std::vector<std::size_t> DirectionIndex::nearest_k(std::size_t i, int k) const {
  const std::size_t want = std::min<std::size_t>(static_cast<std::size_t>(std::max(k, 0)), unit_.empty() ? 0 : unit_.size() - 1);
  std::vector<std::pair<double, std::uint32_t>> best;  // (chord², index), sorted, at most `want`
  if (want == 0) return {};
  best.reserve(want + 1);
  const Eigen::Vector3d& d = unit_[i];
  int c[3];
  cell_of(d, c);
  for (int r = 0; r <= g_; ++r) {
    visit_shell(c, r, [&](std::uint32_t p) {
      if (p == i) return;
      const std::pair<double, std::uint32_t> cand((unit_[p] - d).squaredNorm(), p);
      if (best.size() == want && !(cand < best.back())) return;
      best.insert(std::upper_bound(best.begin(), best.end(), cand), cand);
      if (best.size() > want) best.pop_back();
    });
    const double reach = r * h_;
    if (best.size() == want && best.back().first <= reach * reach) break;
  }
  std::vector<std::size_t> out;
  out.reserve(best.size());
  for (const auto& b : best) out.push_back(b.second);
  return out;
}

std::vector<double> interommatidial_angles_rad(const std::vector<Eigen::Vector3d>& directions, int neighbours) {
  if (directions.size() < 2)
    throw InputError("", 0, "ommatidia", "interommatidial angles need at least 2 ommatidia in an eye");
  if (neighbours < 1) throw InputError("", 0, "neighbours", "must be at least 1");
  const DirectionIndex index(directions);
  std::vector<double> out(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const auto nn = index.nearest_k(i, neighbours);
    double sum = 0;
    for (std::size_t j : nn) sum += angle_between_rad(index.direction(i), index.direction(j));
    out[i] = sum / static_cast<double>(nn.size());  // nn is never empty: size >= 2
  }
  return out;
}

}  // namespace beeview::render
