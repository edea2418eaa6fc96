// Render basics: ommatidium directions and image output.
#include <gtest/gtest.h>


#include <cmath>
#include <filesystem>

#include "beeview/eyemodel/zone_routine.h"
#include "beeview/render/directions.h"
#include "beeview/render/image.h"

using namespace beeview::render;

TEST(Directions, FollowTheCameraFrameConvention) {
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-15; };
  EXPECT_TRUE(near(direction_from_angles(0, 0), {0, 0, -1}));    // ahead = -z
  EXPECT_TRUE(near(direction_from_angles(90, 0), {1, 0, 0}));    // right = +x
  EXPECT_TRUE(near(direction_from_angles(-90, 0), {-1, 0, 0}));  // left
  EXPECT_TRUE(near(direction_from_angles(0, 90), {0, 1, 0}));    // up = +y
  EXPECT_TRUE(near(direction_from_angles(180, 0), {0, 0, 1}));   // behind
}

// Each ommatidium axis of the published eye converts back to its own
// azimuth/elevation (to 1e-9 degrees; a in (-180, 180]).
TEST(Directions, RoundTripForThePublishedEye) {
  using namespace beeview::eye;
  const Eye eye = generate_eye(honeybee(), BorderMethod::Linear, clean_profile());
  double worst = 0;
  for (const auto& o : eye.ommatidia) {
    const Eigen::Vector3d d = direction_from_angles(o.azimuth_deg, o.elevation_deg);
    ASSERT_NEAR(d.norm(), 1.0, 1e-15);
    double a, e;
    angles_from_direction(d, a, e);
    const double a_expected = o.azimuth_deg > 180 ? o.azimuth_deg - 360 : o.azimuth_deg;
    worst = std::max({worst, std::fabs(a - a_expected), std::fabs(e - o.elevation_deg)});
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Image, ToByteRoundsAndClamps) {
  EXPECT_EQ(to_byte(0.0f), 0);
  EXPECT_EQ(to_byte(1.0f), 255);
  EXPECT_EQ(to_byte(0.5f), 128);
  EXPECT_EQ(to_byte(-3.0f), 0);
  EXPECT_EQ(to_byte(7.0f), 255);
  EXPECT_EQ(to_byte(NAN), 0);
}

TEST(Image, WritesAPngThatReadsBackExactly) {
  Image img(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = (x * 50 + y * 20 + c * 7) / 255.0f;
  const std::string path = (std::filesystem::temp_directory_path() / "beeview_image_test.png").string();
  write_image(img, path);
  const Image back = read_image(path);  // test_image_io.cpp checks the reader against OpenImageIO
  ASSERT_EQ(back.width(), 5);
  ASSERT_EQ(back.height(), 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(to_byte(back.at(x, y, c)), x * 50 + y * 20 + c * 7);
  std::filesystem::remove(path);
  EXPECT_THROW(write_image(Image(), path), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}
