// beeview core: a spatial index of unit vectors (a k-d tree over the 3D
// vectors; angles are monotone in the chord length, so nearest = smallest
// angle). Used by the eye metrics (eyemodel) and the local acceptance rule
// (render).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace beeview {

// Angle between two vectors in degrees, [0, 180] (atan2 of |a x b| and a.b:
// accurate for tiny and near-180 angles alike; any lengths > 0).
double angle_between_deg(const std::array<double, 3>& a, const std::array<double, 3>& b);

// Spatial index of unit vectors (a k-d tree over the 3D vectors; angles are
// monotone in the chord length, so nearest = smallest angle).
class DirectionIndex {
 public:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  DirectionIndex() = default;
  // Vectors need unit length (not checked beyond finiteness: throws
  // std::invalid_argument for non-finite components).
  explicit DirectionIndex(std::vector<std::array<double, 3>> unit_vectors);

  std::size_t size() const { return points_.size(); }
  const std::array<double, 3>& vector(std::size_t i) const { return points_[i]; }
  // Nearest vector to v (unit) other than `exclude`: {index, angle in
  // degrees}; {npos, inf} if there is none.
  std::pair<std::size_t, double> nearest(const std::array<double, 3>& v, std::size_t exclude = npos) const;
  // The k nearest (fewer if the index is smaller), sorted by angle, without `exclude`.
  std::vector<std::pair<std::size_t, double>> k_nearest(const std::array<double, 3>& v, std::size_t k,
                                                        std::size_t exclude = npos) const;
  // Indices of all vectors within radius_deg (inclusive) of v, appended to out (unsorted).
  void within(const std::array<double, 3>& v, double radius_deg, std::vector<std::size_t>& out) const;

 private:
  struct Node {
    int axis;  // 0..2; -1 = leaf
    double split;
    std::size_t begin, end;  // range in order_
    std::size_t left, right;
  };
  std::size_t build(std::size_t begin, std::size_t end, int depth);
  std::vector<std::array<double, 3>> points_;
  std::vector<std::size_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace beeview
