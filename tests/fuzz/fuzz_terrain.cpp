// libFuzzer harness: the raster-to-mesh step (terrain::load_terrain, GDAL
// and PROJ underneath; docs/field-sites.md). Two modes:
//
// * An input that starts with a TIFF signature ("II" or "MM") is written as
//   the DEM file itself: malformed TIFFs must give an InputError.
// * Any other input is decoded into a small DEM (2..64 posts a side), and
//   optionally an orthophoto, written with terrain::write_geotiff: a header
//   (sizes, CRS from a short list or none, geotransform with rotation,
//   nodata, patch size) and then one byte per post for its height, with
//   codes for NaN, infinities, huge values and the nodata value.
//
// Either load_terrain throws InputError naming the DEM or the orthophoto
// with a reason, or the scene is finite (bounds, origin, every hit below a
// few vertical rays), has at most 2 (W-1)(H-1) triangles, and its patch and
// post counts agree with each other.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "beeview/render/camera.h"
#include "beeview/terrain/demo_site.h"
#include "beeview/terrain/terrain.h"
#include "fuzz_util.h"

namespace {

using namespace beeview;

// Reads the input front to back; past its end every value is 0.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t u8() { return at < size ? data[at++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  double f64() {
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= static_cast<std::uint64_t>(u8()) << (8 * k);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  // Mostly `typical + offset * scale`; some selector values give the odd
  // numbers a raster can hold.
  double number(double typical, double scale) {
    const std::uint8_t s = u8();
    switch (s) {
      case 250: return std::numeric_limits<double>::quiet_NaN();
      case 251: return std::numeric_limits<double>::infinity();
      case 252: return -std::numeric_limits<double>::infinity();
      case 253: return 1e308;
      case 254: return f64();
      case 255: return 0;
      default: return typical + (static_cast<std::int16_t>(u16()) / 256.0) * scale * (1 + s % 4);
    }
  }
};

struct CrsChoice {
  const char* code;
  double x, y;  // a point inside its area of use
  double unit;  // CRS units per metre (about)
};
constexpr CrsChoice kCrs[] = {{"EPSG:25832", 491420, 5629290, 1},   {"EPSG:4326", 8.88, 50.81, 1 / 111e3},
                              {"EPSG:2056", 2600000, 1200000, 1},   {"EPSG:27700", 530000, 180000, 1},
                              {"EPSG:32632", 491420, 5629290, 1},   {"", 491420, 5629290, 1}};
constexpr int kCrsCount = sizeof kCrs / sizeof kCrs[0];

// A geotransform near `crs`'s point: origin, post size, rotation.
std::array<double, 6> geotransform(Bytes& in, const CrsChoice& crs, int w, int h) {
  const double post = std::pow(2.0, in.u8() % 16 - 6) * crs.unit;  // 1/64 .. 512 m
  const double angle = (in.u8() % 8 == 0) ? in.number(0, 0.5) : 0;   // rotated now and then
  const double cs = std::cos(angle), sn = std::sin(angle);
  std::array<double, 6> g{in.number(crs.x - w * post / 2, 50 * crs.unit), post * cs, post * sn,
                          in.number(crs.y + h * post / 2, 50 * crs.unit), post * sn, -post * cs};
  // Now and then one term straight from the input.
  const std::uint8_t odd = in.u8();
  if (odd < 6) g[odd] = in.number(g[odd], std::fabs(g[odd]) + 1);
  return g;
}

// One post's height: mostly a hill of `relief`, else the odd values a DEM may hold.
double height(Bytes& in, double base, double relief, std::optional<double> nodata) {
  const std::uint8_t s = in.u8();
  switch (s) {
    case 240: return std::numeric_limits<double>::quiet_NaN();
    case 241: return std::numeric_limits<double>::infinity();
    case 242: return -std::numeric_limits<double>::infinity();
    case 243: return 3.0e38;
    case 244: return -3.0e38;
    case 245: return 1e9;
    case 246: return nodata ? *nodata : 0;
    case 247: return in.number(base, relief);
    default: return base + (s - 120) * relief / 120;
  }
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz: %s\n", what);
  std::abort();
}

void check_terrain(const terrain::Terrain& t) {
  const terrain::TerrainInfo& info = t.info;
  const int W = info.dem.width, H = info.dem.height;
  const std::size_t cells = static_cast<std::size_t>(W - 1) * (H - 1);
  if (info.valid_posts + info.nodata_posts != static_cast<std::size_t>(W) * H) fail("post counts do not add up");
  if (info.valid_posts == 0) fail("a terrain without a valid post was built");
  if (t.scene.triangle_count() > 2 * cells) fail("more triangles than 2 per cell");
  if (info.mesh_triangles > t.scene.triangle_count()) fail("more hole-patch triangles than triangles");
  if ((info.mesh_patches == 0) != (info.mesh_triangles == 0)) fail("triangle patches without triangles");
  // Grid patches are whole cells: what the triangle patches leave is an even count.
  const std::size_t grid_triangles = t.scene.triangle_count() - info.mesh_triangles;
  if (grid_triangles % 2 != 0) fail("grid patches with an odd triangle count");
  if ((info.grid_patches == 0) != (grid_triangles == 0)) fail("grid patches without cells");
  fuzz::require_finite(info.min_height_m, "minimum height");
  fuzz::require_finite(info.max_height_m, "maximum height");
  if (info.min_height_m > info.max_height_m) fail("minimum height above the maximum");
  if (!(info.ortho_coverage >= 0 && info.ortho_coverage <= 1)) fail("orthophoto coverage outside [0, 1]");
  fuzz::require_finite(info.origin.lat_deg, "origin latitude");
  fuzz::require_finite(info.origin.lon_deg, "origin longitude");
  fuzz::require_finite(info.origin.height_m, "origin height");
  fuzz::require_scene(t.scene);  // a triangle (an empty terrain is an error, as an empty OBJ), finite bounds
  const Eigen::Vector3d lo = t.scene.bounds_min(), hi = t.scene.bounds_max();
  // The scene has the DEM's shape: over a DEM in metres less than 100 km
  // across, the bounds span the heights (the ground's curvature there is
  // under 1 km) and, without holes, the posts' extent on the ground (map
  // scale errors of these CRSs are well under 10 %).
  const std::string& code = info.dem.crs_code;
  const bool metres = code == "EPSG:25832" || code == "EPSG:2056" || code == "EPSG:27700" || code == "EPSG:32632";
  const double side_x = (W - 1) * info.dem.pixel_size_x, side_y = (H - 1) * info.dem.pixel_size_y;
  if (metres && info.dem.vertical_crs.empty() && std::max(side_x, side_y) < 1e5) {
    if (hi.y() - lo.y() < 0.99 * (info.max_height_m - info.min_height_m) - 1e3)
      fail("the scene's height span is smaller than the DEM's");
    if (info.nodata_posts == 0 && std::hypot(hi.x() - lo.x(), hi.z() - lo.z()) < 0.9 * std::max(side_x, side_y))
      fail("the scene is smaller on the ground than the DEM");
  }
  // Vertical rays over the bounds: a hit is finite and within them. Rays
  // start within render::kMaxCoordinate_m (Scene::distance's domain): a
  // scene reaching beyond it (posts kilometres apart) is not probed.
  if (std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) + 1 > render::kMaxCoordinate_m) return;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) {
      const Eigen::Vector3d top(lo.x() + (hi.x() - lo.x()) * i / 4, hi.y() + 1, lo.z() + (hi.z() - lo.z()) * j / 4);
      const auto d = t.scene.distance(top, {0, -1, 0});
      if (!d) continue;
      fuzz::require_finite(*d, "hit distance");
      if (*d < 0 || top.y() - *d < lo.y() - 1e-3 * (1 + std::fabs(lo.y()))) fail("hit below the scene's bounds");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dem = fuzz::scratch_dir() + "/dem.tif";
  const std::string ortho_path = fuzz::scratch_dir() + "/ortho.tif";
  terrain::TerrainOptions options;
  options.dem = dem;
  if (size >= 2 && ((data[0] == 'I' && data[1] == 'I') || (data[0] == 'M' && data[1] == 'M'))) {
    fuzz::write_scratch("dem.tif", fuzz::as_text(data, size));
    options.patch_posts = 9;
  } else {
    Bytes in{data, size};
    const int w = 2 + in.u8() % 63, h = 2 + in.u8() % 63;
    const std::uint8_t flags = in.u8();
    const CrsChoice& crs = kCrs[in.u8() % kCrsCount];
    options.patch_posts = 9 + in.u8() % 24;
    terrain::RasterSpec spec;
    spec.width = w, spec.height = h;
    spec.crs = crs.code;
    spec.with_geotransform = (flags & 0x40) == 0 || (flags & 0x80) == 0;
    spec.geotransform = geotransform(in, crs, w, h);
    if (flags & 1) spec.nodata = in.number(-9999, 100);
    const double base = in.number(200, 100), relief = std::ldexp(1.0, in.u8() % 12 - 2);
    std::vector<double> z(static_cast<std::size_t>(w) * h);
    for (double& v : z) v = height(in, base, relief, spec.nodata);
    try {
      terrain::write_geotiff(dem, spec, [&](int r, double* v) {
        std::copy(z.begin() + static_cast<std::ptrdiff_t>(r) * w, z.begin() + static_cast<std::ptrdiff_t>(r + 1) * w, v);
      });
      if (flags & 2) {
        terrain::RasterSpec o;
        o.width = 1 + in.u8() % 64, o.height = 1 + in.u8() % 64;
        const std::uint8_t oflags = in.u8();
        o.bands = (oflags & 3) == 0 ? 1 : (oflags & 3) == 1 ? 3 : (oflags & 3) == 2 ? 4 : 2;
        o.byte = (oflags & 0x1c) != 0x1c;  // now and then Float32, which an orthophoto may not be
        const CrsChoice& ocrs = (oflags & 0x20) ? kCrs[in.u8() % kCrsCount] : crs;
        o.crs = ocrs.code;
        o.geotransform = geotransform(in, ocrs, o.width, o.height);
        terrain::write_geotiff(ortho_path, o, [&](int r, double* v) {
          for (int k = 0; k < o.width * o.bands; ++k) v[k] = (r * 37 + k * 11) % 256;
        });
        options.ortho = ortho_path;
      }
    } catch (const InputError&) {
      return 0;  // the writer refused the spec (e.g. a CRS PROJ cannot build): nothing to load
    }
  }
  try {
    const terrain::Terrain t = terrain::load_terrain(options);
    check_terrain(t);
  } catch (const InputError& e) {
    if (e.reason().empty() || !(e.file() == dem || (options.ortho && e.file() == *options.ortho))) {
      std::fprintf(stderr, "fuzz: error without a proper location: '%s'\n", e.what());
      std::abort();
    }
  }
  return 0;
}
