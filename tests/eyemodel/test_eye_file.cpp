// The .eye interchange format: reading, writing, round trips, bad lines.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"
#include "test_util.h"

using namespace beeview;
using namespace beeview::eye;

TEST(EyeFile, ReadsTheMicroCtEyes) {
  const std::pair<const char*, std::size_t> files[] = {
      {"AM_60185-real.eye", 6374}, {"AM_60186-real.eye", 6500}, {"BT_77970-real.eye", 5746}, {"1000-equidistant.eye", 1000}};
  for (const auto& [name, count] : files) {
    const auto eye = load_eye_file(test::data_path(std::string("data/eyes/") + name));
    EXPECT_EQ(eye.size(), count) << name;
    for (const auto& o : eye) {
      ASSERT_NEAR(std::hypot(o.direction[0], o.direction[1], o.direction[2]), 1.0, 1e-12);
      ASSERT_GT(o.acceptance_rad, 0);
    }
  }
  EXPECT_NEAR(load_eye_file(test::data_path("data/eyes/AM_60185-real.eye"))[0].acceptance_rad, 0.0453785606, 1e-12);
}

TEST(EyeFile, ExportImportRoundTripKeepsDirectionsAndAngles) {
  std::vector<Direction> right;
  for (const auto& o : generate_eye(honeybee(), BorderMethod::Linear, clean_profile()).ommatidia)
    right.push_back({o.azimuth_deg, o.elevation_deg});
  const auto records = eye_file_from_directions(right, 2.6, 1.2, 0.27, 2.6);
  ASSERT_EQ(records.size(), 2 * right.size());
  const auto back = parse_eye_file(format_eye_file(records), "mem");
  ASSERT_EQ(back.size(), records.size());
  double worst = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::fabs(back[i].direction[k] - records[i].direction[k]));
      EXPECT_EQ(back[i].position_mm[k], records[i].position_mm[k]);
    }
    EXPECT_EQ(back[i].acceptance_rad, 2.6 * M_PI / 180);
    EXPECT_EQ(back[i].focal_offset_mm, 0.27);
    // The direction is the zone model's azimuth/elevation (left eye mirrored).
    const auto& d = right[i % right.size()];
    const double a = (i < right.size() ? -1 : 1) * d.azimuth_deg * M_PI / 180, e = d.elevation_deg * M_PI / 180;
    EXPECT_NEAR(back[i].direction[0], std::cos(e) * std::sin(a), 1e-9);
    EXPECT_NEAR(back[i].direction[1], std::sin(e), 1e-9);
    EXPECT_NEAR(back[i].direction[2], -std::cos(e) * std::cos(a), 1e-9);
  }
  EXPECT_LT(worst, 1e-15);
  // Right-eye lenses lie on the sphere of radius 1.2 mm around (+1.3, 0, 0).
  const auto& r = back[right.size() + 10];
  EXPECT_NEAR(std::hypot(r.position_mm[0] - 1.3, r.position_mm[1], r.position_mm[2]), 1.2, 1e-12);
}

TEST(EyeFile, MalformedLinesNameLineAndField) {
  auto error = [](const std::string& text) {
    try {
      parse_eye_file(text, "bad.eye");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string ok = "0 0 0 0 0 1 0.045 0.27\n";
  EXPECT_EQ(error(ok + "0 0 0 0 0 1 0.045\n"), "bad.eye:2: expected 8 numbers (position xyz, axis xyz, acceptance, focal offset), got 7");
  EXPECT_EQ(error(ok + ok + "0 0 nan 0 0 1 0.045 0.27\n"), "bad.eye:3: position_z: not a finite number: 'nan'");
  EXPECT_EQ(error("0 0 0 0 0 0 0.045 0.27\n"), "bad.eye:1: axis: zero-length axis direction");
  EXPECT_EQ(error("0 0 0 0 0 1 0 0.27\n"), "bad.eye:1: acceptance_rad: must be in (0, pi) radians");
  EXPECT_EQ(error("0 0 0 0 0 1 0.045 -1\n"), "bad.eye:1: focal_offset: must be >= 0");
  EXPECT_EQ(error("# only a comment\n"), "bad.eye: no ommatidia in file");
  EXPECT_THROW(eye_file_from_directions({{0, 0}}, 2.6, 0, 0.27, 2), InputError);
}
