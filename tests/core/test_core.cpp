// The core library: what every layer uses (core/include/beeview/core).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/core/atomic_file.h"
#include "beeview/core/csv.h"
#include "beeview/core/direction_index.h"
#include "beeview/core/input_error.h"
#include "beeview/core/monotone_cubic.h"
#include "test_util.h"

using namespace beeview;

// The message names the file, line and field in that order; the parts stay readable.
TEST(InputError, NamesFileLineAndField) {
  const InputError e("a.json", 3, "border.lateral", "must be a pair");
  EXPECT_STREQ(e.what(), "a.json:3: border.lateral: must be a pair");
  EXPECT_EQ(e.file(), "a.json");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "border.lateral");
  EXPECT_STREQ(InputError("", 0, "--samples", "must be at least 1").what(), "--samples: must be at least 1");
}

// A writer that throws leaves neither the file nor its temporary; one that
// succeeds replaces the file whole.
TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  beeview::test::TempDir dir;
  const std::string path = dir.path() + "/out.txt";
  write_file_atomic(path, "old\n");
  EXPECT_THROW(write_via_temporary(path,
                                   [](const std::string& tmp) {
                                     write_file_atomic(tmp, "half");
                                     throw std::runtime_error("disk full");
                                   }),
               std::runtime_error);
  EXPECT_EQ(beeview::test::read_text(path), "old\n");
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"out.txt"});
  write_file_atomic(path, "new\n");
  EXPECT_EQ(beeview::test::read_text(path), "new\n");
}

// Monotone data give a monotone interpolant through every knot (Fritsch and
// Carlson 1980); Flat keeps each piece within its knots at an extremum.
TEST(MonotoneCubic, InterpolatesTheKnotsAndStaysMonotone) {
  const std::vector<double> x = {0, 1, 2, 3, 4, 5}, y = {0, 0.1, 2, 2.05, 5, 5};
  const MonotoneCubic f(x, y);
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_DOUBLE_EQ(f.evaluate(x[k]), y[k]);
  double last = -1;
  for (int i = 0; i <= 5000; ++i) {
    const double v = f.evaluate(i * 1e-3);
    EXPECT_GE(v, last - 1e-12) << i * 1e-3;
    last = v;
  }
  const MonotoneCubic peak({0, 1, 2}, {0, 1, 0}, MonotoneCubic::Extrema::Flat);
  for (int i = 0; i <= 200; ++i) EXPECT_LE(peak.evaluate(i * 1e-2), 1.0 + 1e-12);
  EXPECT_THROW(MonotoneCubic({0, 0}, {1, 2}), std::invalid_argument);
}

// Nearest neighbours of the k-d tree equal a brute-force search.
TEST(DirectionIndex, NearestAndWithinEqualABruteForceSearch) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  auto unit = [&] {
    std::array<double, 3> v{g(rng), g(rng), g(rng)};
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return std::array<double, 3>{v[0] / n, v[1] / n, v[2] / n};
  };
  std::vector<std::array<double, 3>> points(2000);
  for (auto& p : points) p = unit();
  const DirectionIndex index(points);
  auto angle_deg = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    const double d = std::clamp(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], -1.0, 1.0);
    return std::acos(d) * kRadToDeg;
  };
  for (int q = 0; q < 200; ++q) {
    const auto v = unit();
    std::size_t best = 0;
    for (std::size_t i = 1; i < points.size(); ++i)
      if (angle_deg(v, points[i]) < angle_deg(v, points[best])) best = i;
    const auto [i, a] = index.nearest(v);
    EXPECT_EQ(i, best);
    EXPECT_NEAR(a, angle_deg(v, points[best]), 1e-6);
    std::vector<std::size_t> near;
    index.within(v, 10, near);
    std::size_t expected = 0;
    for (const auto& p : points) expected += angle_deg(v, p) <= 10;
    EXPECT_EQ(near.size(), expected);
  }
  EXPECT_THROW(DirectionIndex({{NAN, 0, 1}}), std::invalid_argument);
}

TEST(Csv, CellsAreTrimmedAndATrailingCommaIsAnEmptyCell) {
  EXPECT_EQ(beeview::csv_cells(" a , b ,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(beeview::csv_cells("a,b,"), (std::vector<std::string>{"a", "b", ""}));
  EXPECT_EQ(beeview::csv_cells("a,b,\r"), (std::vector<std::string>{"a", "b", ""}));  // CRLF: one empty cell, not two
  EXPECT_EQ(beeview::csv_cells(""), std::vector<std::string>{});
  EXPECT_EQ(beeview::trim_blanks(" \t x y\r"), "x y");
}
