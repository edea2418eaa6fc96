// Writing georeferenced rasters (GeoTIFF, with GDAL), and a synthetic field
// site made of them: a DEM of rolling hills and an orthophoto of fields,
// hedges and tracks, for the benchmarks (beeview demo-site) and the tests.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>

namespace beeview::terrain {

struct RasterSpec {
  int width = 0, height = 0, bands = 1;   // pixels (>= 1), bands (>= 1)
  bool byte = false;                      // 8-bit bands, else Float32
  std::array<double, 6> geotransform{};   // GDAL's (see RasterSummary)
  std::string crs;                        // "EPSG:25832" etc.; "" writes none (for tests of bad input)
  bool with_geotransform = true;          // false writes none (for tests of bad input)
  std::optional<double> nodata;           // band 1..n nodata value
};

// Writes a tiled GeoTIFF (BigTIFF when large) atomically: `row(r, values)`
// fills row r (0 = top) as width x bands values, pixel-interleaved. Throws
// InputError naming the path when GDAL cannot write it or the CRS is unknown.
void write_geotiff(const std::string& path, const RasterSpec& spec,
                   const std::function<void(int row, double* values)>& row);

struct DemoSiteOptions {
  int dem_posts = 5000;       // posts per side, [16, 30000]
  double post_m = 1.0;        // DEM spacing (metres), (0, 1000]
  int ortho_per_post = 5;     // orthophoto pixels per DEM post and side, [1, 20]
  std::string crs = "EPSG:25832";
  // The site's centre in the CRS; not given: the point near the demo world
  // (EPSG:25832 491420, 5629290, in Marburg) transformed into the CRS.
  std::optional<double> centre_x, centre_y;
};

// The demo site's default centre (EPSG:25832) and where it is in another CRS
// (x, y in its units). Throws InputError naming --crs if PROJ cannot put it there.
inline constexpr double kDemoSiteCentreX = 491420, kDemoSiteCentreY = 5629290;
std::pair<double, double> demo_site_centre(const std::string& crs);

struct DemoSite {
  std::string dem, ortho;  // the files written
};

// Writes dir/dem.tif (Float32 heights: rolling hills, 0..~40 m relief) and
// dir/ortho.tif (RGB) covering the same ground. `progress` hears each file.
DemoSite write_demo_site(const std::string& dir, const DemoSiteOptions& options,
                         const std::function<void(const std::string&)>& progress = {});

// The demo site's height (metres) at map offset (dx, dy) metres from its centre.
double demo_site_height_m(double dx_m, double dy_m);

}  // namespace beeview::terrain
