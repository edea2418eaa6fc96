// The two-eye layout of the bee image and the agent output.
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"
#include "beeview/render/compound_eye.h"
#include "agent_util.h"

using namespace beeview;
using namespace beeview::render;

namespace {
std::vector<eye::Direction> published() {
  return eye::load_ommatidia_csv(std::string(BEEVIEW_TEST_DATA_DIR) + "/ommatidia_reference_linear.csv");
}
std::vector<eye::Direction> directions(const eye::Eye& e) {
  std::vector<eye::Direction> d;
  for (const auto& o : e.ommatidia) d.push_back({o.azimuth_deg, o.elevation_deg});
  return d;
}
}  // namespace

// Thesis §4.3: the published eye gives 452 x 524 at s = 4 and 112 x 131 at s = 1
// (columns -8..46, rows -65..65).
TEST(CompoundEye, PublishedEyeHasTheThesisImageSize) {
  const CompoundEye eye(published(), 2.6);
  EXPECT_EQ(eye.image_width(4), 452);
  EXPECT_EQ(eye.image_height(4), 524);
  EXPECT_EQ(eye.image_width(1), 112);
  EXPECT_EQ(eye.image_height(1), 131);
  EXPECT_EQ(eye.size(), 2 * 5440u);
}

TEST(CompoundEye, LeftEyeIsTheMirrorOfTheRight) {
  const CompoundEye eye(published(), 2.6);
  for (std::size_t i = 0; i < eye.ommatidia(1).size(); ++i) {
    EXPECT_EQ(eye.ommatidia(0)[i].azimuth_deg, -eye.ommatidia(1)[i].azimuth_deg);
    EXPECT_EQ(eye.ommatidia(0)[i].elevation_deg, eye.ommatidia(1)[i].elevation_deg);
    EXPECT_EQ(eye.ommatidia(0)[i].column, -eye.ommatidia(1)[i].column);
  }
}

// Every ommatidium gets its own square, inside its half of the image, and
// odd rows (by ROW INDEX; the thesis shifted by elevation sign, docs/clean-vs-thesis.md) are shifted half a square
// towards the lateral side; checked for an eye with an even number of rows
// above the equator (the 1.5x species: rows -44..44).
TEST(CompoundEye, SquaresAreDisjointAndHexOffsetFollowsTheRowIndex) {
  eye::Species s = eye::honeybee();
  s.angles = {3.6, 5.55, 6.9, 2.25, 6.75};
  const eye::Eye e = eye::generate_eye(s, eye::BorderMethod::Linear, eye::clean_profile());
  const CompoundEye eye(directions(e), 2.6);
  const int px = 4, w = eye.image_width(px);
  for (int side = 0; side < 2; ++side) {
    std::set<std::pair<int, int>> used;
    for (std::size_t i = 0; i < eye.ommatidia(side).size(); ++i) {
      int x0, y0;
      eye.pixel(side, i, px, x0, y0);
      const auto& o = eye.ommatidia(side)[i];
      EXPECT_TRUE(used.insert({x0, y0}).second);
      EXPECT_EQ(y0 % px, 0);
      const bool odd = o.row % 2 != 0;
      // Right eye: odd rows +s/2; left eye: even rows +s/2 (odd rows sit s/2 further left).
      const int rel = x0 - (side == 1 ? w / 2 + px : 0);  // from the eye's left edge
      EXPECT_EQ(rel % px, side == 1 ? (odd ? px / 2 : 0) : (odd ? 0 : px / 2)) << side << " row " << o.row;
      if (side == 0) {
        EXPECT_LE(x0 + px, w / 2 - px);
      } else {
        EXPECT_GE(x0, w / 2 + px);
      }
      EXPECT_LE(x0 + px, w);
    }
  }
  // The equator row is row 0 and the top row is row 0 of the image.
  int x0, y0;
  eye.pixel(1, 0, px, x0, y0);  // (0, 0)
  EXPECT_EQ(eye.ommatidia(1)[0].row, 0);
  EXPECT_EQ(y0, 44 * px);
}

TEST(CompoundEye, PaintFillsSquaresAndAgentOutputHasOneRecordEach) {
  const eye::Eye e = eye::generate_eye(eye::honeybee(), eye::BorderMethod::Linear, eye::clean_profile());
  const CompoundEye eye(directions(e), 2.6);
  std::vector<Rgb> colours(eye.size());
  for (std::size_t i = 0; i < colours.size(); ++i) colours[i] = {i < eye.ommatidia(0).size() ? 1.0f : 0.0f, 0.5f, 0.25f};
  const Image img = eye.paint(colours, 2);
  int x0, y0;
  eye.pixel(0, 10, 2, x0, y0);
  EXPECT_EQ(img.at(x0 + 1, y0 + 1, 0), 1.0f);
  eye.pixel(1, 10, 2, x0, y0);
  EXPECT_EQ(img.at(x0, y0, 0), 0.0f);
  EXPECT_EQ(img.at(x0, y0, 1), 0.5f);
  EXPECT_EQ(img.at(img.width() / 2, 0, 1), 0.0f);  // the gap stays black

  const std::string csv = agent_csv(eye, colours, Pose());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), test::kAgentCsvHeader);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), eye.size() + 1);
  const std::string npy = agent_npy(eye, colours, Pose());
  ASSERT_EQ(npy.compare(0, 6, "\x93NUMPY"), 0);
  const std::size_t header = 10 + static_cast<unsigned char>(npy[8]) + 256 * static_cast<unsigned char>(npy[9]);
  EXPECT_EQ(header % 64, 0u);
  EXPECT_NE(npy.find("'shape': (" + std::to_string(eye.size()) + ", 10)"), std::string::npos);
  ASSERT_EQ(npy.size(), header + eye.size() * 10 * 8);
  double row[10];
  std::memcpy(row, npy.data() + header + 8 * 10 * eye.ommatidia(0).size(), sizeof row);  // first right-eye record
  EXPECT_EQ(row[0], 1.0);
  EXPECT_EQ(row[1], 0.0);
  EXPECT_EQ(row[2], 0.0);  // (0, 0)
  EXPECT_EQ(row[6], 0.25);
  // Straight ahead, for the default pose looking along -z.
  EXPECT_EQ(row[7], 0.0);
  EXPECT_EQ(row[8], 0.0);
  EXPECT_EQ(row[9], -1.0);
}

// The agent output's dir columns: each ommatidium's axis in the world frame
// for the pose rendered: its (azimuth, elevation) direction turned by the
// pose's rotation, unit length; for the default pose (looking along -z) and
// a turned one, for a zone-model eye and one read from an ommatidia CSV; the
// NPY holds the same numbers as the CSV.
TEST(CompoundEye, AgentDirectionsAreTheAxesTurnedByThePose) {
  const eye::Eye generated = eye::generate_eye(eye::honeybee(), eye::BorderMethod::Linear, eye::clean_profile());
  const std::vector<eye::Direction> from_csv =
      eye::parse_ommatidia_csv("10,5\n-30.5,60\n120,-45\n", "<test csv>");
  // Each eye with its right eye's first direction (the left eye's first is its mirror image).
  const std::pair<CompoundEye, eye::Direction> eyes[2] = {
      {CompoundEye(directions(generated), 2.6), {generated.ommatidia[0].azimuth_deg, generated.ommatidia[0].elevation_deg}},
      {CompoundEye(from_csv, 2.6), from_csv[0]}};
  Pose turned;
  turned.set_position({3, -2, 7});
  const Eigen::Vector3d forward(0.6, -0.3, 0.74);
  turned.set_direction(forward);
  const std::pair<Pose, Eigen::Matrix3d> poses[2] = {{Pose(), Eigen::Matrix3d::Identity()},
                                                     {turned, test::look_rotation(forward)}};
  for (const auto& [eye, right0] : eyes)
    for (const auto& [pose, rotation] : poses) {
      const std::vector<Rgb> colours(eye.size(), Rgb{0.5f, 0.25f, 1});
      const std::vector<test::AgentRecord> rows = test::parse_agent_csv(agent_csv(eye, colours, pose));
      ASSERT_EQ(rows.size(), eye.size());
      // The first ommatidium (left eye, index 0).
      const Eigen::Vector3d first = rotation * test::camera_direction(-right0.azimuth_deg, right0.elevation_deg);
      EXPECT_LT((Eigen::Vector3d(rows[0][7], rows[0][8], rows[0][9]) - first).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_EQ(test::expect_agent_directions(rows, rotation), eye.size());
      // The NPY's columns 7-9 are the CSV's (which prints them round-trip exact).
      const std::string npy = agent_npy(eye, colours, pose);
      const std::size_t header = 10 + static_cast<unsigned char>(npy[8]) + 256 * static_cast<unsigned char>(npy[9]);
      for (std::size_t k = 0; k < rows.size(); k += 97) {
        double row[10];
        std::memcpy(row, npy.data() + header + 8 * 10 * k, sizeof row);
        for (int c = 0; c < 10; ++c) EXPECT_EQ(row[c], rows[k][c]) << k << " column " << c;
      }
    }
}

// The zone-model path is unchanged by the .eye support: rows layout by
// default, one ray origin per eye, the thesis image size; the panel layout
// is available on request and switching back restores the rows.
TEST(CompoundEye, ZoneModelEyeKeepsRowsLayoutAndOneOriginPerEye) {
  CompoundEye eye(published(), 2.6);
  EXPECT_TRUE(eye.has_rows());
  EXPECT_EQ(eye.layout(), EyeLayout::Rows);
  EXPECT_FALSE(eye.has_ommatidium_origins());
  eye.set_offset_m(1, {1e-3, 0, 0});
  EXPECT_FALSE(eye.has_ommatidium_origins());  // the eye offset is not a per-ommatidium origin
  EXPECT_TRUE(eye.ray_origin_m(1, 5, Pose()).isApprox(Eigen::Vector3d(1e-3, 0, 0)));
  eye.set_layout(EyeLayout::Panels);
  EXPECT_NE(eye.image_width(4), 452);
  eye.set_layout(EyeLayout::Rows);
  EXPECT_EQ(eye.image_width(4), 452);
  EXPECT_EQ(eye.image_height(4), 524);
  EXPECT_THROW(eye.set_acceptance_deg(0, 0, 180.0), InputError);
  eye.set_acceptance_deg(0, 3, 3.5);
  EXPECT_EQ(eye.ommatidia(0)[3].acceptance_deg, 3.5);
  EXPECT_EQ(eye.ommatidia(1)[3].acceptance_deg, 2.6);
}
