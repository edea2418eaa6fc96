// Field sites from rasters on the command line: demo-site writes them, scene
// info describes them, render sees them; the same for the other scene kinds.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::out_of;
using beeview::test::run_cli;
using beeview::test::TempDir;

TEST(CliFieldSite, DemoSiteSceneInfoAndRenderAgree) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-site --dem-size 40 --post-m 2 --ortho-per-post 3 --out site", dir.path()).exit_code, 0);
  // What scene info says follows from the options: 40 x 40 posts of 2 m, a 120 x 120 photo of 2/3 m pixels,
  // centred on the default site centre 491420, 5629290 (so 491380 .. 491460).
  ASSERT_EQ(run_cli("scene info site/dem.tif --ortho site/ortho.tif", dir.path()).exit_code, 0);
  const std::string info = out_of(dir.path());
  for (const char* line : {"  size        40 x 40 pixels, 1 band (Float32)\n",
                           "  CRS         ETRS89 / UTM zone 32N, EPSG:25832\n",
                           "  pixel       2 x 2 CRS units\n",
                           "  extent      x 491380 .. 491460, y 5629250 .. 5629330\n",
                           "  terrain     up to 3042 triangles (2 per cell; nodata cells are holes)\n",
                           "  size        120 x 120 pixels, 3 bands (Byte)\n",
                           "  pixel       0.666667 x 0.666667 CRS units\n"})
    EXPECT_NE(info.find(line), std::string::npos) << line << "in:\n" << info;
  // A bee view at a place given in the DEM's CRS, 3 m above the ground.
  const auto r = run_cli("render --dem site/dem.tif --ortho site/ortho.tif --at-crs EPSG:25832,491410,5629300 "
                         "--height-above-ground 3 --quality fast -o bee.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 m above the ground"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(3042 triangles"), std::string::npos) << r.err;
  // OBJ scenes: the thesis canvas is one textured quad.
  ASSERT_EQ(run_cli("scene info '" + beeview::test::data_path("data/test_canvas/test_scene.obj") + "'", dir.path()).exit_code, 0);
  EXPECT_NE(out_of(dir.path()).find("triangles     2 (4 vertices)\n"), std::string::npos) << out_of(dir.path());
  // --ortho drapes on a DEM only.
  const auto bad = run_cli("scene info '" + beeview::test::data_path("data/test_canvas/test_scene.obj") + "' --ortho site/ortho.tif", dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--ortho: drapes an orthophoto on a DEM, not on a mesh scene"), std::string::npos) << bad.err;
}

// A DEM's scene frame is ENU at its centre: scene info refuses an axis
// convention for one, as render's --dem does, instead of ignoring it.
TEST(CliFieldSite, SceneInfoOfADemRefusesAnAxisConvention) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-site --dem-size 16 --out site", dir.path()).exit_code, 0);
  for (const char* axes : {"z-up", "left-handed"}) {
    const auto r = run_cli(std::string("scene info site/dem.tif --axes ") + axes, dir.path());
    EXPECT_EQ(r.exit_code, 2) << axes;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
              "--axes: has no effect with a DEM (the terrain is in ENU: x east, y up, z south)") << r.err;
  }
  EXPECT_EQ(run_cli("scene info site/dem.tif --axes y-up", dir.path()).exit_code, 0);
}

// demo-site's --crs is checked as an option before anything is written: an
// unknown CRS was reported as an error of the DEM file, and a geographic one
// wrote a site whose metre offsets were taken as degrees (scene info and
// render then refused it as outside the domain of WGS 84).
TEST(CliFieldSite, DemoSiteRefusesUnknownAndGeographicCrsAsOptionErrors) {
  TempDir dir;
  const auto unknown = run_cli("demo-site --dem-size 16 --crs EPSG:999999 --out a", dir.path());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err.rfind("--crs: unknown coordinate reference system 'EPSG:999999'", 0), 0u) << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("a/dem.tif")));
  const auto geographic = run_cli("demo-site --dem-size 16 --crs EPSG:4326 --out b", dir.path());
  EXPECT_EQ(geographic.exit_code, 2);
  EXPECT_EQ(geographic.err.substr(0, geographic.err.find('\n')),
            "--crs: must be a projected CRS in metres, not the geographic WGS 84") << geographic.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b/dem.tif")));
  EXPECT_EQ(run_cli("demo-site --dem-size 16 --crs EPSG:32632 --out c", dir.path()).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir.file("c/dem.tif")));
}
