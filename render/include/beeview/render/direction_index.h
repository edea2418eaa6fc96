// Nearest-neighbour search among unit directions (ommatidium axes): a bucket
// grid over the cube [-1, 1]³ that holds the unit vectors. On the unit sphere
// the chord |a - b| = 2 sin(angle / 2) grows with the great-circle angle, so
// the Euclidean neighbours are the angular neighbours. Queries look at grid
// shells around the query's cell until no unvisited cell can hold a nearer
// direction: O(k) per query for evenly spread directions, no O(N²) pass
// (13 000 directions: a few milliseconds for all 6-neighbour lists).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beeview::render {

class DirectionIndex {
 public:
  // directions: non-zero, finite vectors (normalised here). May be empty.
  // Throws InputError on a zero-length or non-finite vector.
  explicit DirectionIndex(const std::vector<Eigen::Vector3d>& directions);

  std::size_t size() const { return unit_.size(); }
  const Eigen::Vector3d& direction(std::size_t i) const { return unit_[i]; }

  // Index of the direction nearest to unit vector d whose great-circle angle
  // to d is at most max_angle_rad (in [0, pi]); -1 if there is none.
  long nearest(const Eigen::Vector3d& d, double max_angle_rad) const;

  // The min(k, size() - 1) directions nearest to direction i, itself
  // excluded, nearest first (ties: lower index first). k >= 0.
  std::vector<std::size_t> nearest_k(std::size_t i, int k) const;

 private:
  // Visits the cells of shell r (Chebyshev distance r from cell c) and calls
  // f(point index) for every direction in them.
  template <class F>
  void visit_shell(const int c[3], int r, F&& f) const;
  void cell_of(const Eigen::Vector3d& d, int c[3]) const;

  std::vector<Eigen::Vector3d> unit_;
  int g_ = 1;          // cells per axis
  double h_ = 2.0;     // cell size (chord units)
  std::vector<std::uint32_t> start_;  // g³ + 1 offsets into order_
  std::vector<std::uint32_t> order_;  // direction indices sorted by cell
};

// Mean great-circle angle (radians) from each direction to its
// min(neighbours, N - 1) nearest other directions. neighbours >= 1. Throws
// InputError when there are fewer than 2 directions.
std::vector<double> interommatidial_angles_rad(const std::vector<Eigen::Vector3d>& directions, int neighbours = 6);

// Great-circle angle (radians, [0, pi]) between two non-zero vectors.
double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace beeview::render
