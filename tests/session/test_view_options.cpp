// The session library's view options: "not given" is std::optional (no
// sentinel value), errors name the option as OptionError, and the pose and
// sampler follow what was given.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/core/input_error.h"
#include "beeview/render/quality.h"
#include "beeview/render/scene.h"
#include "beeview/session/pose.h"
#include "beeview/session/view_options.h"
#include "beeview/session/view_setup.h"
#include "test_util.h"

namespace {
using beeview::test::option_error;
using beeview::OptionError;
using beeview::session::ViewOptions;

// A flat ground square at y = 0, 200 m across, centred on the origin.
beeview::render::Scene ground() {
  beeview::render::SceneBuilder b;
  const int m = b.add_material({});
  b.add_mesh({-100, 0, -100, 100, 0, -100, 100, 0, 100, -100, 0, 100}, {}, {0, 2, 1, 0, 3, 2}, {-1, -1, -1, -1, -1, -1}, m);
  return std::move(b).build(beeview::render::TextureFilter::Bilinear);
}


TEST(ViewOptions, ZeroMetresAboveTheGroundIsAHeightNotANotGiven) {
  const beeview::render::Scene scene = ground();
  ViewOptions o;
  o.scene = "ground.obj";  // a scene of the user's: the default view starts at its centre
  o.height_above_ground_m = 0.0;
  EXPECT_NEAR(beeview::session::make_pose(o, scene, nullptr).position().y(), 0.0, 1e-9);
  o.height_above_ground_m = 12.5;
  EXPECT_NEAR(beeview::session::make_pose(o, scene, nullptr).position().y(), 12.5, 1e-9);
  o.height_above_ground_m.reset();  // not given: the default view height
  EXPECT_NEAR(beeview::session::make_pose(o, scene, nullptr).position().y(), beeview::session::kDefaultViewHeight_m, 1e-9);
}

TEST(ViewOptions, HeadingZeroIsNorthAndNeedsAGeoreference) {
  ViewOptions o;
  o.heading_deg = 0.0;  // a real heading (north), not "not given"
  EXPECT_EQ(option_error([&] { beeview::session::check_view_options(o, nullptr); }),
            std::make_pair(std::string("--heading"), std::string("needs a georeferenced scene (<scene>.georef.json)")));
  o.heading_deg.reset();
  EXPECT_NO_THROW(beeview::session::check_view_options(o, nullptr));
}

TEST(ViewOptions, SamplerFollowsTheOverridesOfThePreset) {
  ViewOptions o;
  const auto& balanced = beeview::render::quality_preset("balanced");
  EXPECT_EQ(beeview::session::make_sampler(o).sample_count(), beeview::render::Sampler(balanced.sampler, balanced.requested_samples).sample_count());
  o.samples = 16;
  o.sampler = "square";
  const beeview::render::Sampler s = beeview::session::make_sampler(o);
  EXPECT_EQ(s.sample_count(), 16);
  EXPECT_EQ(s.kind(), beeview::render::SamplerKind::Square);
  o.samples = 0;  // given, and wrong: an error naming the option, not the preset's count
  EXPECT_EQ(option_error([&] { beeview::session::make_sampler(o); }),
            std::make_pair(std::string("--samples"), std::string("must be at least 1")));
}

TEST(ViewOptions, ErrorsNameTheOptionAsInputErrorsWithoutAFile) {
  ViewOptions o;
  o.at_utm = "32n,491419,north,250";
  o.up = {0, 0, 0};
  try {
    beeview::session::check_view_options(o, nullptr);
    FAIL() << "no error";
  } catch (const beeview::InputError& e) {  // what Python sees as beeview.InputError
    EXPECT_EQ(e.file(), "");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()), "--up: must not be the zero vector");
  }
  double h = 0;
  EXPECT_EQ(option_error([&] { beeview::session::parse_at_utm(*o.at_utm, h); }),
            std::make_pair(std::string("--at-utm"), std::string("northing: not a finite number: 'north'")));
}

// A C++ caller gets the checks the command line's parser makes: names from
// their lists, list lengths and ranges (no read past a one-value --sun).
TEST(ViewOptions, NamesListLengthsAndRangesAreCheckedWithoutTheCommandLine) {
  const auto error_of = [](auto change) {
    ViewOptions o;
    change(o);
    return option_error([&] { beeview::session::check_view_options(o, nullptr); });
  };
  EXPECT_EQ(error_of([](ViewOptions& o) { o.sun = {120}; }),
            std::make_pair(std::string("--sun"), std::string("expects HEADING,ELEVATION")));
  EXPECT_EQ(error_of([](ViewOptions& o) { o.axes = "x-up"; }),
            std::make_pair(std::string("--axes"), std::string("must be one of y-up, z-up, left-handed, not 'x-up'")));
  EXPECT_EQ(error_of([](ViewOptions& o) { o.texture_filter = "cubic"; }).first, "--texture-filter");
  EXPECT_EQ(error_of([](ViewOptions& o) { o.pitch_deg = 91; }),
            std::make_pair(std::string("--pitch"), std::string("must be in [-90, 90], got 91")));
  EXPECT_EQ(error_of([](ViewOptions& o) { o.haze_m = 0.0; }).first, "--haze");
}

}  // namespace
