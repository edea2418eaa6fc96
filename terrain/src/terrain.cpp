#include "beeview/terrain/terrain.h"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "beeview/core/input_error.h"
#include "beeview/geo/local_frame.h"
#include "beeview/terrain/crs.h"
#include "crs_impl.h"

namespace beeview::terrain {

namespace {

struct GdalClose {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, GdalClose>;

Dataset open_raster(const std::string& path) {
  ensure_gdal();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "", "not a regular file");
  CPLErrorReset();
  Dataset ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  if (!ds) throw InputError(path, 0, "", "GDAL cannot read it as a raster (" + gdal_last_error() + ")");
  if (ds->GetRasterCount() < 1) throw InputError(path, 0, "bands", "the raster has no bands");
  return ds;
}

const OGRSpatialReference& raster_crs(GDALDataset& ds, const std::string& path) {
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (!srs || srs->IsEmpty())
    throw InputError(path, 0, "CRS",
                     "the raster has no coordinate reference system; declare it, e.g. gdal_edit.py -a_srs EPSG:25832 " +
                         std::filesystem::path(path).filename().string());
  return *srs;
}

RasterSummary summarise(GDALDataset& ds, const std::string& path) {
  RasterSummary s;
  s.path = path;
  s.width = ds.GetRasterXSize();
  s.height = ds.GetRasterYSize();
  s.bands = ds.GetRasterCount();
  GDALRasterBand* band = ds.GetRasterBand(1);
  s.data_type = GDALGetDataTypeName(band->GetRasterDataType());
  double* g = s.geotransform.data();
  if (ds.GetGeoTransform(g) != CE_None)
    throw InputError(path, 0, "geotransform",
                     "the raster has no geotransform, so its pixels have no place on the ground; add one, e.g. "
                     "gdal_edit.py -a_ullr ULX ULY LRX LRY");
  const Crs crs = crs_from_ogr(raster_crs(ds, path));
  s.crs_name = crs.name();
  s.crs_code = crs.code();
  s.vertical_crs = crs.vertical_name();
  s.crs_wkt = crs.wkt();
  const double det = g[1] * g[5] - g[2] * g[4];
  if (!std::isfinite(det) || det == 0 || !std::isfinite(g[0]) || !std::isfinite(g[3]))
    throw InputError(path, 0, "geotransform", "the geotransform is singular or not finite");
  s.rotated = g[2] != 0 || g[4] != 0;
  s.pixel_size_x = std::hypot(g[1], g[4]);
  s.pixel_size_y = std::hypot(g[2], g[5]);
  s.min_x = s.min_y = std::numeric_limits<double>::infinity();
  s.max_x = s.max_y = -s.min_x;
  for (int k = 0; k < 4; ++k) {
    const double c = (k & 1) ? s.width : 0, r = (k & 2) ? s.height : 0;
    const double x = g[0] + c * g[1] + r * g[2], y = g[3] + c * g[4] + r * g[5];
    s.min_x = std::min(s.min_x, x), s.max_x = std::max(s.max_x, x);
    s.min_y = std::min(s.min_y, y), s.max_y = std::max(s.max_y, y);
  }
  int has = 0;
  const double nd = band->GetNoDataValue(&has);
  if (has) s.nodata = nd;
  return s;
}

// Map coordinates of post (pixel centre) (c, r).
void post_xy(const RasterSummary& s, double c, double r, double& x, double& y) {
  const auto& g = s.geotransform;
  x = g[0] + (c + 0.5) * g[1] + (r + 0.5) * g[2];
  y = g[3] + (c + 0.5) * g[4] + (r + 0.5) * g[5];
}

// Pixel coordinates (continuous, corner-based) of map point (x, y).
void pixel_of(const RasterSummary& s, double x, double y, double& px, double& py) {
  const auto& g = s.geotransform;
  const double det = g[1] * g[5] - g[2] * g[4];
  const double dx = x - g[0], dy = y - g[3];
  px = (g[5] * dx - g[2] * dy) / det;
  py = (-g[4] * dx + g[1] * dy) / det;
}

bool is_valid(float z, const std::optional<double>& nodata) {
  return std::isfinite(z) && !(nodata && static_cast<double>(z) == static_cast<float>(*nodata));
}

// The Earth's surface lies within about 11 km of the ellipsoid: a height
// beyond 100 km (the bound of --at-lla's and --at-crs's heights) is no
// terrain, most often an undeclared nodata value such as -3.4e38, and would
// put the posts where float positions cannot hold the grid.
constexpr double kMaxHeight_m = 1e5;

void check_height(float z, int c, int r, const RasterSummary& dem) {
  if (std::fabs(z) <= kMaxHeight_m) return;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "post (%d, %d) has the height %.9g m, beyond +-100 km: no terrain; if the value marks missing "
                "heights, declare it as the nodata value, e.g. gdal_edit.py -a_nodata %.9g %s",
                c, r, z, z, std::filesystem::path(dem.path).filename().c_str());
  throw InputError(dem.path, 0, "band 1", buf);
}

// A coarse lattice of exactly transformed values over the posts, read
// bilinearly in between: the exact maps (PROJ, LocalCartesian) are smooth
// at the lattice's scale, so this saves ~25 M transforms for 1 m posts over
// 5 km at an error of order (spacing)^2 / Earth radius.
struct Lattice {
  std::vector<int> cols, rows;  // post indices of the nodes, first 0, last W-1
  int step = 1, channels = 0;
  std::vector<double> values;   // per node (row-major), `channels` values

  Lattice(int width, int height, int step_posts, int nchannels) : step(step_posts), channels(nchannels) {
    for (int c = 0; c < width - 1; c += step) cols.push_back(c);
    cols.push_back(width - 1);
    for (int r = 0; r < height - 1; r += step) rows.push_back(r);
    rows.push_back(height - 1);
    values.assign(cols.size() * rows.size() * channels, 0.0);
  }
  double* node(std::size_t i, std::size_t j) { return &values[(j * cols.size() + i) * channels]; }
  const double* node(std::size_t i, std::size_t j) const { return &values[(j * cols.size() + i) * channels]; }
  void at(int c, int r, double* out) const {
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(c / step), cols.size() - 2);
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(r / step), rows.size() - 2);
    const double tx = static_cast<double>(c - cols[i]) / (cols[i + 1] - cols[i]);
    const double ty = static_cast<double>(r - rows[j]) / (rows[j + 1] - rows[j]);
    const double *a = node(i, j), *b = node(i + 1, j), *d = node(i, j + 1), *e = node(i + 1, j + 1);
    for (int k = 0; k < channels; ++k)
      out[k] = (1 - ty) * ((1 - tx) * a[k] + tx * b[k]) + ty * ((1 - tx) * d[k] + tx * e[k]);
  }
};

int lattice_step(const RasterSummary& dem, bool geographic) {
  // At most ~50 m between nodes, at most 16 posts.
  const double post_m = geographic ? std::max(dem.pixel_size_x, dem.pixel_size_y) * 111e3
                                   : std::max(dem.pixel_size_x, dem.pixel_size_y);
  return std::clamp(static_cast<int>(50.0 / std::max(post_m, 1e-9)), 1, 16);
}

struct Opened {
  Dataset dem_ds, ortho_ds;
  TerrainInfo info;
  std::optional<Crs> dem_crs, ortho_crs;
};

// Pixel coordinates in the orthophoto of n DEM map points (NaN where the
// transformation fails).
void ortho_pixels(const Opened& o, std::size_t n, double* x, double* y) {
  const CrsTransform t(o.dem_crs->horizontal(), *o.ortho_crs, o.info.ortho->path, "CRS");
  t.transform(n, x, y, nullptr);
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(x[k])) pixel_of(*o.info.ortho, x[k], y[k], x[k], y[k]);
}

Opened open_terrain(const TerrainOptions& options) {
  if (options.patch_posts < 9 || options.patch_posts > 4097)
    throw InputError("", 0, "patch_posts", "must be 9..4097 posts");
  Opened o;
  o.dem_ds = open_raster(options.dem);
  TerrainInfo& info = o.info;
  info.dem = summarise(*o.dem_ds, options.dem);
  o.dem_crs = crs_from_ogr(raster_crs(*o.dem_ds, options.dem));
  if (info.dem.width < 2 || info.dem.height < 2)
    throw InputError(options.dem, 0, "size", "a DEM needs at least 2 x 2 posts");
  if (options.ortho) {
    o.ortho_ds = open_raster(*options.ortho);
    info.ortho = summarise(*o.ortho_ds, *options.ortho);
    o.ortho_crs = crs_from_ogr(raster_crs(*o.ortho_ds, *options.ortho)).horizontal();
    const int nb = info.ortho->bands;
    for (int b = 1; b <= std::min(nb, 3); ++b)
      if (o.ortho_ds->GetRasterBand(b)->GetRasterDataType() != GDT_Byte)
        throw InputError(*options.ortho, 0, "bands",
                         "orthophoto bands must be 8-bit (Byte), band " + std::to_string(b) + " is " +
                             GDALGetDataTypeName(o.ortho_ds->GetRasterBand(b)->GetRasterDataType()) +
                             "; convert it, e.g. gdal_translate -ot Byte -scale");
    if (nb == 2) throw InputError(*options.ortho, 0, "bands", "an orthophoto has 1 (grey), 3 (RGB) or 4 (RGBA) bands, not 2");
    // Held whole at 3 bytes per pixel (with a 1-pixel border, in 4 x 4 tiles).
    const double texels = std::ceil((info.ortho->width + 2) / 4.0) * 4 * std::ceil((info.ortho->height + 2) / 4.0) * 4;
    if (texels > static_cast<double>(render::Texture::kMaxPackedTexels))
      throw InputError(*options.ortho, 0, "size",
                       "the orthophoto has " + std::to_string(info.ortho->width) + " x " +
                           std::to_string(info.ortho->height) + " pixels, more than the " +
                           std::to_string(render::Texture::kMaxPackedTexels / 1000000) +
                           " million a texture holds; reduce it, e.g. gdal_translate -outsize 50% 50%");
    // Overlap: the DEM's outline in the orthophoto's pixels.
    std::vector<double> x, y;
    const int n = 64;
    for (int k = 0; k <= n; ++k)
      for (int side = 0; side < 4; ++side) {
        const double t = static_cast<double>(k) / n;
        const double c = side == 0 ? t * (info.dem.width - 1) : side == 1 ? info.dem.width - 1 : side == 2 ? (1 - t) * (info.dem.width - 1) : 0;
        const double r = side == 0 ? 0 : side == 1 ? t * (info.dem.height - 1) : side == 2 ? info.dem.height - 1 : (1 - t) * (info.dem.height - 1);
        double px, py;
        post_xy(info.dem, c, r, px, py);
        x.push_back(px), y.push_back(py);
      }
    ortho_pixels(o, x.size(), x.data(), y.data());
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (std::isfinite(x[k])) lo_x = std::min(lo_x, x[k]), hi_x = std::max(hi_x, x[k]), lo_y = std::min(lo_y, y[k]), hi_y = std::max(hi_y, y[k]);
    if (!(hi_x > 0 && lo_x < info.ortho->width && hi_y > 0 && lo_y < info.ortho->height)) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "the orthophoto does not overlap the DEM %s: it covers x %.10g..%.10g, y %.10g..%.10g in %s, "
                    "the DEM x %.10g..%.10g, y %.10g..%.10g in %s",
                    options.dem.c_str(), info.ortho->min_x, info.ortho->max_x, info.ortho->min_y, info.ortho->max_y,
                    info.ortho->crs_name.c_str(), info.dem.min_x, info.dem.max_x, info.dem.min_y, info.dem.max_y,
                    info.dem.crs_name.c_str());
      throw InputError(*options.ortho, 0, "extent", buf);
    }
  }
  // The origin: the DEM's centre, at the height of the valid post nearest to it.
  const int cc = info.dem.width / 2, cr = info.dem.height / 2, half = 16;
  const int c0 = std::max(0, cc - half), r0 = std::max(0, cr - half);
  const int w = std::min(info.dem.width - c0, 2 * half + 1), h = std::min(info.dem.height - r0, 2 * half + 1);
  std::vector<float> win(static_cast<std::size_t>(w) * h);
  GDALRasterBand* band = o.dem_ds->GetRasterBand(1);
  if (band->RasterIO(GF_Read, c0, r0, w, h, win.data(), w, h, GDT_Float32, 0, 0, nullptr) != CE_None)
    throw InputError(options.dem, 0, "", "cannot read its heights (" + gdal_last_error() + ")");
  double z0 = 0, best = INFINITY;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float z = win[static_cast<std::size_t>(r) * w + c];
      const double d = std::hypot(c0 + c - cc, r0 + r - cr);
      if (!is_valid(z, info.dem.nodata)) continue;
      check_height(z, c0 + c, r0 + r, info.dem);
      if (d < best) best = d, z0 = z;
    }
  double x0, y0;
  post_xy(info.dem, cc, cr, x0, y0);
  info.origin = lla_from_crs(*o.dem_crs, x0, y0, z0, options.dem, "CRS");
  if (info.dem.vertical_crs.empty()) {
    info.heights = "heights taken as ellipsoidal (WGS 84): the DEM declares no vertical CRS (heights above a geoid "
                   "then differ from the --at-lla / --at-utm heights by the geoid's height; --height-above-ground "
                   "is unaffected)";
  } else {
    // PROJ without the geoid model's grid falls back to a null vertical shift.
    const geo::LatLonHeight flat = lla_from_crs(o.dem_crs->horizontal(), x0, y0, z0, options.dem, "CRS");
    info.heights = std::fabs(flat.height_m - info.origin.height_m) > 1e-6
                       ? "heights in " + info.dem.vertical_crs + ", converted to ellipsoidal (WGS 84) by PROJ"
                       : "heights in " + info.dem.vertical_crs +
                             ", but PROJ has no geoid model for it on this machine: taken as ellipsoidal (WGS 84)";
  }
  return o;
}

// The ENU position (scene axes: x east, y up, z south) of a post is
// p0 + z * dz, p0 and dz bilinear on the lattice; the lattice holds the
// exact ENU of each node at heights 0 and 1000 (in the DEM's vertical datum).
Lattice position_lattice(const Opened& o, const geo::LocalFrame& frame) {
  const RasterSummary& dem = o.info.dem;
  Lattice lat(dem.width, dem.height, lattice_step(dem, o.dem_crs->is_geographic()), 6);
  const std::size_t n = lat.cols.size() * lat.rows.size();
  std::vector<double> x(2 * n), y(2 * n), z(2 * n);
  for (std::size_t j = 0; j < lat.rows.size(); ++j)
    for (std::size_t i = 0; i < lat.cols.size(); ++i) {
      const std::size_t k = j * lat.cols.size() + i;
      post_xy(dem, lat.cols[i], lat.rows[j], x[k], y[k]);
      x[n + k] = x[k], y[n + k] = y[k];
      z[k] = 0, z[n + k] = 1000;
    }
  const CrsTransform t(*o.dem_crs, Crs::wgs84_3d(), dem.path, "CRS");
  bool placed = t.transform(2 * n, x.data(), y.data(), z.data());
  // Geographic CRSs pass any longitude through: the local frame takes [-540, 540).
  for (std::size_t k = 0; k < 2 * n && placed; ++k) placed = std::fabs(y[k]) <= 90 && x[k] >= -540 && x[k] < 540;
  if (!placed) throw InputError(dem.path, 0, "CRS", "some posts lie outside the domain of " + dem.crs_name);
  for (std::size_t j = 0; j < lat.rows.size(); ++j)
    for (std::size_t i = 0; i < lat.cols.size(); ++i) {
      const std::size_t k = j * lat.cols.size() + i;
      const auto a = frame.to_enu({y[k], x[k], z[k]});
      const auto b = frame.to_enu({y[n + k], x[n + k], z[n + k]});
      double* v = lat.node(i, j);
      v[0] = a[0], v[1] = a[2], v[2] = -a[1];
      v[3] = (b[0] - a[0]) / 1000, v[4] = (b[2] - a[2]) / 1000, v[5] = -(b[1] - a[1]) / 1000;
    }
  return lat;
}

// Orthophoto pixel coordinates (px, py) of each lattice node.
Lattice ortho_lattice(const Opened& o, const Lattice& like) {
  const RasterSummary& dem = o.info.dem;
  Lattice lat(dem.width, dem.height, like.step, 2);
  const std::size_t n = lat.cols.size() * lat.rows.size();
  std::vector<double> x(n), y(n);
  for (std::size_t j = 0; j < lat.rows.size(); ++j)
    for (std::size_t i = 0; i < lat.cols.size(); ++i)
      post_xy(dem, lat.cols[i], lat.rows[j], x[j * lat.cols.size() + i], y[j * lat.cols.size() + i]);
  ortho_pixels(o, n, x.data(), y.data());
  for (std::size_t k = 0; k < n; ++k) {
    // A node PROJ cannot place reads the grey border.
    lat.values[2 * k] = std::isfinite(x[k]) ? x[k] : -1e6;
    lat.values[2 * k + 1] = std::isfinite(y[k]) ? y[k] : -1e6;
  }
  return lat;
}

// The orthophoto as a texture with a one-texel grey border (what the
// terrain shows outside the photo: uv clamps to it).
render::Texture read_ortho(GDALDataset& ds, const RasterSummary& s) {
  const int w = s.width, h = s.height;
  render::Texture tex(render::Texture::Storage::Packed, w + 2, h + 2);  // 3 bytes per pixel
  std::vector<std::uint8_t> grey(3 * static_cast<std::size_t>(w + 2), 128);
  tex.set_row(0, grey.data());
  tex.set_row(h + 1, grey.data());
  const int bands = s.bands >= 3 ? 3 : 1;
  int band_map[3] = {1, 2, 3};
  if (bands == 1) band_map[1] = band_map[2] = 1;
  const GDALColorTable* palette = ds.GetRasterBand(1)->GetColorTable();
  const bool indexed = bands == 1 && palette && ds.GetRasterBand(1)->GetColorInterpretation() == GCI_PaletteIndex;
  const int strip = 256;
  std::vector<std::uint8_t> buf(3 * static_cast<std::size_t>(w) * strip);
  std::vector<std::uint8_t> row(3 * static_cast<std::size_t>(w + 2), 128);
  for (int r0 = 0; r0 < h; r0 += strip) {
    const int rows = std::min(strip, h - r0);
    if (ds.RasterIO(GF_Read, 0, r0, w, rows, buf.data(), w, rows, GDT_Byte, 3, band_map, 3, 3 * static_cast<GSpacing>(w), 1,
                    nullptr) != CE_None)
      throw InputError(s.path, 0, "", "cannot read the orthophoto's pixels (" + gdal_last_error() + ")");
    for (int r = 0; r < rows; ++r) {
      const std::uint8_t* src = &buf[3 * static_cast<std::size_t>(w) * r];
      if (indexed) {
        for (int c = 0; c < w; ++c) {
          const GDALColorEntry* e = palette->GetColorEntry(src[3 * c]);
          row[3 * (c + 1)] = e ? static_cast<std::uint8_t>(e->c1) : 0;
          row[3 * (c + 1) + 1] = e ? static_cast<std::uint8_t>(e->c2) : 0;
          row[3 * (c + 1) + 2] = e ? static_cast<std::uint8_t>(e->c3) : 0;
        }
      } else {
        std::copy(src, src + 3 * static_cast<std::size_t>(w), row.begin() + 3);
      }
      tex.set_row(r0 + r + 1, row.data());
    }
  }
  return tex;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RasterSummary read_raster_summary(const std::string& path) {
  const Dataset ds = open_raster(path);
  return summarise(*ds, path);
}

TerrainInfo inspect_terrain(const TerrainOptions& options) { return open_terrain(options).info; }

bool over_dem(const TerrainInfo& info, const geo::LatLonHeight& p) {
  const Crs dem_crs = Crs::from_user_input(info.dem.crs_wkt, info.dem.path, "CRS");
  const CrsTransform t(Crs::wgs84_3d(), dem_crs, info.dem.path, "CRS");
  double x = p.lon_deg, y = p.lat_deg, z = p.height_m;
  if (!t.transform(1, &x, &y, &z)) return false;
  double px, py;
  pixel_of(info.dem, x, y, px, py);
  return px >= 0 && px <= info.dem.width && py >= 0 && py <= info.dem.height;
}

geo::GeoReference terrain_georeference(const TerrainInfo& info) {
  return geo::GeoReference(info.origin, geo::GeoReference::default_axes());
}

Terrain load_terrain(const TerrainOptions& options, const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const auto t0 = std::chrono::steady_clock::now();
  Opened o = open_terrain(options);
  TerrainInfo& info = o.info;
  const RasterSummary& dem = info.dem;
  const int W = dem.width, H = dem.height;
  char buf[300];
  std::snprintf(buf, sizeof buf, "terrain: DEM %s, %d x %d posts of %.4g x %.4g %s (%s)", dem.path.c_str(), W, H,
                dem.pixel_size_x, dem.pixel_size_y, o.dem_crs->is_geographic() ? "deg" : "m", dem.crs_name.c_str());
  say(buf);

  // Heights.
  const std::size_t nposts = static_cast<std::size_t>(W) * H;
  std::vector<float> z(nposts);
  if (o.dem_ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, W, H, z.data(), W, H, GDT_Float32, 0, 0, nullptr) != CE_None)
    throw InputError(dem.path, 0, "", "cannot read its heights (" + gdal_last_error() + ")");
  std::vector<std::uint8_t> valid(nposts);
  info.min_height_m = INFINITY, info.max_height_m = -INFINITY;
  for (std::size_t k = 0; k < nposts; ++k) {
    valid[k] = is_valid(z[k], dem.nodata);
    if (valid[k]) {
      check_height(z[k], static_cast<int>(k % W), static_cast<int>(k / W), dem);
      ++info.valid_posts;
      info.min_height_m = std::min(info.min_height_m, static_cast<double>(z[k]));
      info.max_height_m = std::max(info.max_height_m, static_cast<double>(z[k]));
    }
  }
  info.nodata_posts = nposts - info.valid_posts;
  if (info.valid_posts == 0)
    throw InputError(dem.path, 0, "band 1", "every post is nodata: the DEM has no heights");

  // Post positions in the scene frame (float, origin 0: the ENU origin).
  const geo::LocalFrame frame(info.origin);
  const Lattice pos_lat = position_lattice(o, frame);
  auto posts = std::make_shared<std::vector<float>>(3 * nposts + 1, 0.0f);
  tbb::parallel_for(0, H, [&](int r) {
    double v[6];
    for (int c = 0; c < W; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * W + c;
      if (!valid[k]) continue;
      pos_lat.at(c, r, v);
      for (int d = 0; d < 3; ++d) (*posts)[3 * k + d] = static_cast<float>(v[d] + z[k] * v[3 + d]);
    }
  });
  std::vector<float>().swap(z);
  std::snprintf(buf, sizeof buf, "terrain: %zu posts placed (%zu nodata) in %.1f s", info.valid_posts,
                info.nodata_posts, seconds_since(t0));
  say(buf);

  render::SceneBuilder sb;
  sb.set_origin(Eigen::Vector3d::Zero());
  int material;
  std::optional<Lattice> uv_lat;
  int tex_w = 0, tex_h = 0;
  if (info.ortho) {
    const auto t1 = std::chrono::steady_clock::now();
    render::Texture tex = read_ortho(*o.ortho_ds, *info.ortho);
    tex_w = tex.width(), tex_h = tex.height();
    const int t = sb.add_texture(std::move(tex));
    material = sb.add_material({"orthophoto", {0.5f, 0.5f, 0.5f}, t, render::TextureWrap::Clamp});
    uv_lat = ortho_lattice(o, pos_lat);
    std::snprintf(buf, sizeof buf, "terrain: orthophoto %s, %d x %d pixels, read in %.1f s", info.ortho->path.c_str(),
                  info.ortho->width, info.ortho->height, seconds_since(t1));
    say(buf);
  } else {
    material = sb.add_material({"terrain", {0.45f, 0.42f, 0.33f}, -1, render::TextureWrap::Repeat});
  }
  auto post_uv = [&](int c, int r, float* uv) {
    double px[2];
    uv_lat->at(c, r, px);
    uv[0] = static_cast<float>((px[0] + 1) / tex_w);
    uv[1] = static_cast<float>(1 - (px[1] + 1) / tex_h);
  };
  if (info.ortho) {
    std::size_t inside = 0;
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c)
        if (valid[static_cast<std::size_t>(r) * W + c]) {
          double px[2];
          uv_lat->at(c, r, px);
          inside += px[0] >= 0 && px[0] <= info.ortho->width && px[1] >= 0 && px[1] <= info.ortho->height;
        }
    info.ortho_coverage = static_cast<double>(inside) / info.valid_posts;
  }

  // Patches: grids where every post has a height, triangles elsewhere.
  auto add_triangles = [&](int c0, int r0, int w, int h) {
    std::vector<double> p;
    std::vector<float> uv;
    std::vector<std::uint32_t> tri;
    std::vector<std::int64_t> index(static_cast<std::size_t>(w) * h, -1);
    auto vertex = [&](int c, int r) {
      std::int64_t& i = index[static_cast<std::size_t>(r - r0) * w + (c - c0)];
      if (i < 0) {
        i = static_cast<std::int64_t>(p.size() / 3);
        const float* q = &(*posts)[3 * (static_cast<std::size_t>(r) * W + c)];
        p.insert(p.end(), {q[0], q[1], q[2]});
        if (uv_lat) {
          float t[2];
          post_uv(c, r, t);
          uv.insert(uv.end(), {t[0], t[1]});
        }
      }
      return static_cast<std::uint32_t>(i);
    };
    for (int r = r0; r < r0 + h - 1; ++r)
      for (int c = c0; c < c0 + w - 1; ++c) {
        const std::size_t k = static_cast<std::size_t>(r) * W + c;
        if (!(valid[k] && valid[k + 1] && valid[k + W] && valid[k + W + 1])) continue;
        const std::uint32_t a = vertex(c, r), b = vertex(c + 1, r), d = vertex(c, r + 1), e = vertex(c + 1, r + 1);
        tri.insert(tri.end(), {a, b, d, e, d, b});  // Embree's split of a grid cell
      }
    if (tri.empty()) return;
    info.mesh_triangles += tri.size() / 3;
    ++info.mesh_patches;
    std::vector<std::int32_t> uvt;
    if (uv_lat) uvt.assign(tri.begin(), tri.end());
    sb.add_mesh(std::move(p), std::move(uv), std::move(tri), std::move(uvt), material);
  };
  std::function<void(int, int, int, int)> add_patch = [&](int c0, int r0, int w, int h) {
    bool full = true;
    for (int r = r0; r < r0 + h && full; ++r)
      for (int c = c0; c < c0 + w; ++c)
        if (!valid[static_cast<std::size_t>(r) * W + c]) {
          full = false;
          break;
        }
    if (!full) return add_triangles(c0, r0, w, h);
    std::vector<float> uv;
    if (uv_lat) {
      uv.resize(2 * static_cast<std::size_t>(w) * h);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) post_uv(c0 + c, r0 + r, &uv[2 * (static_cast<std::size_t>(r) * w + c)]);
    }
    if (sb.add_grid(posts, static_cast<std::uint32_t>(static_cast<std::size_t>(r0) * W + c0), static_cast<std::uint32_t>(W), w, h, material, uv,
                    1.0 / 16)) {
      ++info.grid_patches;
      return;
    }
    // The orthophoto's mapping is not planar to 1/16 texel over this patch: halve it.
    if (w < 17 || h < 17) return add_triangles(c0, r0, w, h);
    const int wh = w / 2 + 1, hh = h / 2 + 1;  // halves sharing a post row / column
    add_patch(c0, r0, wh, hh);
    add_patch(c0 + wh - 1, r0, w - wh + 1, hh);
    add_patch(c0, r0 + hh - 1, wh, h - hh + 1);
    add_patch(c0 + wh - 1, r0 + hh - 1, w - wh + 1, h - hh + 1);
  };
  const int T = options.patch_posts;
  for (int r0 = 0; r0 < H - 1; r0 += T - 1)
    for (int c0 = 0; c0 < W - 1; c0 += T - 1) add_patch(c0, r0, std::min(T, W - c0), std::min(T, H - r0));
  if (info.grid_patches + info.mesh_patches == 0)
    throw InputError(dem.path, 0, "band 1",
                     "no cell has heights at all four of its posts (" + std::to_string(info.valid_posts) + " of " +
                         std::to_string(nposts) + " posts have heights): the terrain is empty");
  const auto t2 = std::chrono::steady_clock::now();
  render::Scene scene = std::move(sb).build(render::TextureFilter::Bilinear);
  std::snprintf(buf, sizeof buf, "terrain: %zu grid patches, %zu triangle patches (%zu triangles at holes); BVH built in %.1f s; %.1f s in all",
                info.grid_patches, info.mesh_patches, info.mesh_triangles, seconds_since(t2), seconds_since(t0));
  say(buf);
  return {std::move(scene), terrain_georeference(info), info};
}

}  // namespace beeview::terrain
