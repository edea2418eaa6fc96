#include "beeview/core/direction_index.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "beeview/core/angles.h"

namespace beeview {
namespace {
using Vec3 = std::array<double, 3>;
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double chord2(const Vec3& a, const Vec3& b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}
// Chord length of an angle (degrees) on the unit sphere: 2 sin(t/2).
double chord_of_deg(double deg) { return 2.0 * std::sin(std::clamp(deg, 0.0, 180.0) * kDegToRad / 2.0); }
}  // namespace

double angle_between_deg(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const Vec3 c = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::atan2(std::sqrt(dot(c, c)), dot(a, b)) * kRadToDeg;
}

DirectionIndex::DirectionIndex(std::vector<std::array<double, 3>> unit_vectors) : points_(std::move(unit_vectors)) {
  for (const auto& p : points_)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw std::invalid_argument("DirectionIndex: non-finite vector");
  order_.resize(points_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  if (!points_.empty()) {
    nodes_.reserve(2 * points_.size() / 4 + 2);
    build(0, points_.size(), 0);
  }
}

std::size_t DirectionIndex::build(std::size_t begin, std::size_t end, int depth) {
  const std::size_t id = nodes_.size();
  nodes_.push_back({-1, 0.0, begin, end, 0, 0});
  if (end - begin <= 8 || depth > 60) return id;
  double lo[3] = {2, 2, 2}, hi[3] = {-2, -2, -2};
  for (std::size_t k = begin; k < end; ++k)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], points_[order_[k]][c]);
      hi[c] = std::max(hi[c], points_[order_[k]][c]);
    }
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (hi[c] - lo[c] > hi[axis] - lo[axis]) axis = c;
  if (!(hi[axis] - lo[axis] > 0)) return id;  // all points equal
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + static_cast<long>(begin), order_.begin() + static_cast<long>(mid),
                   order_.begin() + static_cast<long>(end),
                   [&](std::size_t a, std::size_t b) { return points_[a][axis] < points_[b][axis]; });
  const double split = points_[order_[mid]][axis];
  const std::size_t left = build(begin, mid, depth + 1);
  const std::size_t right = build(mid, end, depth + 1);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

std::vector<std::pair<std::size_t, double>> DirectionIndex::k_nearest(const std::array<double, 3>& v, std::size_t k,
                                                                       std::size_t exclude) const {
  std::vector<std::pair<std::size_t, double>> out;
  if (k == 0 || nodes_.empty()) return out;
  // Max-heap of (chord^2, index) of the best k so far.
  std::priority_queue<std::pair<double, std::size_t>> best;
  auto bound = [&]() { return best.size() < k ? std::numeric_limits<double>::infinity() : best.top().first; };
  // Depth-first with the near side first: an explicit stack of (node, plane distance^2).
  std::vector<std::pair<std::size_t, double>> work = {{0, 0.0}};
  while (!work.empty()) {
    const auto [id, d2] = work.back();
    work.pop_back();
    if (d2 > bound()) continue;
    const Node& n = nodes_[id];
    if (n.axis < 0) {
      for (std::size_t q = n.begin; q < n.end; ++q) {
        const std::size_t i = order_[q];
        if (i == exclude) continue;
        const double c2 = chord2(points_[i], v);
        if (best.size() < k) {
          best.push({c2, i});
        } else if (c2 < best.top().first) {
          best.pop();
          best.push({c2, i});
        }
      }
      continue;
    }
    const double diff = v[n.axis] - n.split;
    const std::size_t near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    work.push_back({far, std::max(d2, diff * diff)});
    work.push_back({near, d2});
  }
  while (!best.empty()) {
    const std::size_t i = best.top().second;
    best.pop();
    out.push_back({i, angle_between_deg(points_[i], v)});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  });
  return out;
}

std::pair<std::size_t, double> DirectionIndex::nearest(const std::array<double, 3>& v, std::size_t exclude) const {
  const auto r = k_nearest(v, 1, exclude);
  if (r.empty()) return {npos, std::numeric_limits<double>::infinity()};
  return r.front();
}

void DirectionIndex::within(const std::array<double, 3>& v, double radius_deg, std::vector<std::size_t>& out) const {
  if (nodes_.empty() || !(radius_deg >= 0)) return;
  // Chords are monotone in the angle; a relative slack of 1e-12 keeps points
  // exactly on the circle (rounding) inside.
  const double rc = chord_of_deg(radius_deg);
  const double r2 = rc * rc * (1 + 1e-12) + 1e-30;
  std::vector<std::pair<std::size_t, double>> work = {{0, 0.0}};
  while (!work.empty()) {
    const auto [id, d2] = work.back();
    work.pop_back();
    if (d2 > r2) continue;
    const Node& n = nodes_[id];
    if (n.axis < 0) {
      for (std::size_t q = n.begin; q < n.end; ++q) {
        const std::size_t i = order_[q];
        if (chord2(points_[i], v) <= r2) out.push_back(i);
      }
      continue;
    }
    const double diff = v[n.axis] - n.split;
    const std::size_t near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    work.push_back({far, std::max(d2, diff * diff)});
    work.push_back({near, d2});
  }
}

}  // namespace beeview
