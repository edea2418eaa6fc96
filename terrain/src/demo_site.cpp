#include "beeview/terrain/demo_site.h"

#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/terrain/crs.h"
#include "crs_impl.h"

namespace beeview::terrain {

void write_geotiff(const std::string& path, const RasterSpec& spec,
                   const std::function<void(int row, double* values)>& row) {
  ensure_gdal();
  if (spec.width < 1 || spec.height < 1 || spec.bands < 1)
    throw InputError(path, 0, "size", "a raster needs at least 1 x 1 pixels and 1 band");
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw InputError(path, 0, "", "GDAL has no GTiff driver");
  const std::string tmp = path + ".partial";
  const double bytes = static_cast<double>(spec.width) * spec.height * spec.bands * (spec.byte ? 1 : 4);
  CPLStringList opts;
  opts.SetNameValue("TILED", "YES");
  opts.SetNameValue("BIGTIFF", bytes > 3.5e9 ? "YES" : "IF_NEEDED");
  if (spec.bands == 3 && spec.byte) opts.SetNameValue("PHOTOMETRIC", "RGB");
  CPLErrorReset();
  GDALDataset* ds = drv->Create(tmp.c_str(), spec.width, spec.height, spec.bands, spec.byte ? GDT_Byte : GDT_Float32,
                                opts.List());
  if (!ds) throw InputError(path, 0, "", "GDAL cannot create it (" + gdal_last_error() + ")");
  struct Closer {
    GDALDataset* d;
    ~Closer() {
      if (d) GDALClose(d);
    }
  } closer{ds};
  try {
    if (spec.with_geotransform) {
      double g[6];
      for (int k = 0; k < 6; ++k) g[k] = spec.geotransform[k];
      ds->SetGeoTransform(g);
    }
    if (!spec.crs.empty()) {
      const Crs crs = Crs::from_user_input(spec.crs, path, "CRS");
      ds->SetSpatialRef(&crs.impl().srs);
    }
    if (spec.nodata)
      for (int b = 1; b <= spec.bands; ++b) ds->GetRasterBand(b)->SetNoDataValue(*spec.nodata);
    const int strip = 64;
    std::vector<double> values(static_cast<std::size_t>(spec.width) * spec.bands * strip);
    for (int r0 = 0; r0 < spec.height; r0 += strip) {
      const int rows = std::min(strip, spec.height - r0);
      for (int r = 0; r < rows; ++r) row(r0 + r, &values[static_cast<std::size_t>(r) * spec.width * spec.bands]);
      if (ds->RasterIO(GF_Write, 0, r0, spec.width, rows, values.data(), spec.width, rows, GDT_Float64, spec.bands,
                       nullptr, sizeof(double) * spec.bands, sizeof(double) * spec.bands * spec.width, sizeof(double),
                       nullptr) != CE_None)
        throw InputError(path, 0, "", "GDAL cannot write it (" + gdal_last_error() + ")");
    }
    closer.d = nullptr;
    CPLErrorReset();
    GDALClose(ds);  // flushes the file
    if (CPLGetLastErrorType() >= CE_Failure)
      throw InputError(path, 0, "", "GDAL cannot write it (" + gdal_last_error() + ")");
  } catch (...) {
    if (closer.d) GDALClose(closer.d);
    closer.d = nullptr;
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path, 0, "", "cannot move the finished raster into place: " + ec.message());
}

double demo_site_height_m(double dx, double dy) {
  // Rolling hills: a few long waves and a ridge, about 40 m of relief.
  return 220 + 12 * std::sin(dx / 700.0) * std::cos(dy / 900.0) + 8 * std::sin((dx + dy) / 350.0) +
         15 * std::exp(-((dx - 800) * (dx - 800) + (dy + 400) * (dy + 400)) / (2 * 600.0 * 600.0)) +
         1.5 * std::sin(dx / 37.0) * std::sin(dy / 53.0);
}

namespace {
// Field colours of a patchwork: fields of ~60-150 m, tracks and hedges between them.
void site_colour(double dx, double dy, double* rgb) {
  const double fx = std::floor(dx / 97.0), fy = std::floor(dy / 131.0);
  const unsigned h = static_cast<unsigned>(static_cast<long long>(fx * 73856093.0 + fy * 19349663.0)) * 2654435761u;
  static const double kinds[5][3] = {{96, 132, 60}, {160, 150, 90}, {120, 100, 70}, {70, 110, 50}, {190, 180, 120}};
  const double* k = kinds[(h >> 7) % 5];
  const double ux = dx - fx * 97.0, uy = dy - fy * 131.0;
  const bool edge = ux < 2.5 || uy < 2.5;  // tracks and hedges along the field edges
  const double stripe = 0.9 + 0.1 * std::sin((dx * 0.8 + dy * 0.3) * 2.0);  // furrows
  for (int c = 0; c < 3; ++c) rgb[c] = edge ? (c == 1 ? 70 : 50) : std::min(255.0, k[c] * stripe);
}
}  // namespace

std::pair<double, double> demo_site_centre(const std::string& crs) {
  double x = kDemoSiteCentreX, y = kDemoSiteCentreY;
  if (crs == "EPSG:25832" || crs.empty()) return {x, y};
  const CrsTransform t(Crs::from_user_input("EPSG:25832", "", "--crs"), Crs::from_user_input(crs, "", "--crs"), "",
                       "--crs");
  if (!t.transform(1, &x, &y, nullptr) || !std::isfinite(x) || !std::isfinite(y))
    throw InputError("", 0, "--crs", "the demo site's place (51.0 N, 8.9 E) is outside " + crs + "'s area");
  return {x, y};
}

DemoSite write_demo_site(const std::string& dir, const DemoSiteOptions& o,
                         const std::function<void(const std::string&)>& progress) {
  if (o.dem_posts < 16 || o.dem_posts > 30000) throw InputError("", 0, "--dem-size", "must be 16..30000 posts");
  if (!(o.post_m > 0 && o.post_m <= 1000)) throw InputError("", 0, "--post-m", "must be in (0, 1000] metres");
  if (o.ortho_per_post < 1 || o.ortho_per_post > 20) throw InputError("", 0, "--ortho-per-post", "must be 1..20");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "", "cannot create the folder: " + ec.message());
  const int n = o.dem_posts;
  const double half = n * o.post_m / 2;
  double cx = 0, cy = 0;
  if (o.centre_x && o.centre_y) {
    cx = *o.centre_x, cy = *o.centre_y;
  } else {
    std::tie(cx, cy) = demo_site_centre(o.crs);
  }
  RasterSpec dem;
  dem.width = dem.height = n;
  dem.geotransform = {cx - half, o.post_m, 0, cy + half, 0, -o.post_m};
  dem.crs = o.crs;
  const DemoSite out{dir + "/dem.tif", dir + "/ortho.tif"};
  if (progress) progress("demo-site: writing " + out.dem);
  write_geotiff(out.dem, dem, [&](int r, double* v) {
    const double dy = half - (r + 0.5) * o.post_m;
    for (int c = 0; c < n; ++c) v[c] = demo_site_height_m((c + 0.5) * o.post_m - half, dy);
  });
  RasterSpec ortho;
  const int m = n * o.ortho_per_post;
  const double px = o.post_m / o.ortho_per_post;
  ortho.width = ortho.height = m;
  ortho.bands = 3;
  ortho.byte = true;
  ortho.geotransform = {cx - half, px, 0, cy + half, 0, -px};
  ortho.crs = o.crs;
  if (progress) progress("demo-site: writing " + out.ortho);
  write_geotiff(out.ortho, ortho, [&](int r, double* v) {
    const double dy = half - (r + 0.5) * px;
    for (int c = 0; c < m; ++c) site_colour((c + 0.5) * px - half, dy, &v[3 * static_cast<std::size_t>(c)]);
  });
  return out;
}

}  // namespace beeview::terrain
