#include "beeview/render/demo_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "beeview/render/texture.h"

namespace beeview::render {
namespace {


// Integer hash -> [0, 1).
inline double hash01(std::int64_t x, std::int64_t y, unsigned seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    (static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full + 0x632BE59BD9B4E019ull) ^
                    (static_cast<std::uint64_t>(seed) * 0x94D049BB133111EBull);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise in [-1, 1] with period 1 per lattice cell.
double value_noise(double x, double y, unsigned seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = hash01(ix, iy, seed), b = hash01(ix + 1, iy, seed);
  const double c = hash01(ix, iy + 1, seed), d = hash01(ix + 1, iy + 1, seed);
  return 2 * ((a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy) - 1;
}

double fbm(double x, double y, int octaves, unsigned seed) {
  double sum = 0, amp = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(x, y, seed + 101 * o);
    norm += amp;
    amp *= 0.5;
    x *= 2.03;
    y *= 2.03;
  }
  return sum / norm;
}

// Field parcels: a jittered-grid Voronoi diagram with cells of ~110 m.
struct Parcel {
  int id;
  double edge_m;  // distance to the parcel border (approx.)
};
Parcel parcel_at(double x, double z, unsigned seed) {
  const double cell = 110;
  const double gx = x / cell, gz = z / cell;
  const auto ix = static_cast<std::int64_t>(std::floor(gx)), iz = static_cast<std::int64_t>(std::floor(gz));
  double d1 = 1e30, d2 = 1e30;
  std::int64_t best_x = 0, best_z = 0;
  for (std::int64_t j = iz - 1; j <= iz + 1; ++j)
    for (std::int64_t i = ix - 1; i <= ix + 1; ++i) {
      const double px = i + 0.15 + 0.7 * hash01(i, j, seed + 7), pz = j + 0.15 + 0.7 * hash01(i, j, seed + 8);
      const double d = std::hypot(gx - px, gz - pz);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best_x = i;
        best_z = j;
      } else if (d < d2) {
        d2 = d;
      }
    }
  return {static_cast<int>((best_x * 73856093) ^ (best_z * 19349663)), (d2 - d1) * cell / 2};
}

void ground_colour(double x, double z, unsigned seed, std::uint8_t* rgb) {
  static const double palette[][3] = {
      {0.36, 0.52, 0.22}, {0.45, 0.58, 0.25}, {0.70, 0.64, 0.33}, {0.78, 0.70, 0.40}, {0.48, 0.40, 0.28},
      {0.30, 0.45, 0.20}, {0.58, 0.60, 0.30}, {0.62, 0.52, 0.34}, {0.40, 0.55, 0.30}, {0.82, 0.76, 0.48},
  };
  const Parcel p = parcel_at(x, z, seed);
  const double n = fbm(x / 9.0, z / 9.0, 4, seed + 50);
  double r, g, b;
  if (p.edge_m < 2.2) {
    // Paths between fields: light, dusty.
    const double k = 0.72 + 0.06 * n;
    r = k;
    g = k * 0.93;
    b = k * 0.80;
  } else {
    const auto& c = palette[static_cast<unsigned>(p.id) % 10];
    // Crop rows in a per-parcel direction.
    const double angle = kPi * hash01(p.id, 3, seed);
    const double along = x * std::cos(angle) + z * std::sin(angle);
    const double rows = 0.045 * std::sin(2 * kPi * along / 1.6);
    const double shade = 1 + 0.12 * n + rows * (static_cast<unsigned>(p.id) % 3 == 0 ? 0 : 1);
    r = c[0] * shade;
    g = c[1] * shade;
    b = c[2] * shade;
  }
  rgb[0] = static_cast<std::uint8_t>(std::clamp(r, 0.0, 1.0) * 255 + 0.5);
  rgb[1] = static_cast<std::uint8_t>(std::clamp(g, 0.0, 1.0) * 255 + 0.5);
  rgb[2] = static_cast<std::uint8_t>(std::clamp(b, 0.0, 1.0) * 255 + 0.5);
}

void write_texture(const std::string& path, int w, int h, const std::vector<float>& rgb01) {
  Image img(w, h);
  img.data() = rgb01;
  write_image(img, path);
}

struct ObjWriter {
  std::string text;
  long vertex_count = 0, uv_count = 0, triangles = 0;
  char buf[160];
  long v(double x, double y, double z) {
    text.append(buf, std::snprintf(buf, sizeof buf, "v %.3f %.3f %.3f\n", x, y, z));
    return ++vertex_count;
  }
  long vt(double u, double t) {
    text.append(buf, std::snprintf(buf, sizeof buf, "vt %.6f %.6f\n", u, t));
    return ++uv_count;
  }
  void f(long a, long ta, long b, long tb, long c, long tc) {
    text.append(buf, std::snprintf(buf, sizeof buf, "f %ld/%ld %ld/%ld %ld/%ld\n", a, ta, b, tb, c, tc));
    ++triangles;
  }
};

// An icosphere (subdivided once: 80 triangles) as an ellipsoid crown.
void add_crown(ObjWriter& w, double cx, double cy, double cz, double rx, double ry, double rz) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& q : p) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (double& c : q) c /= n;
  }
  std::vector<std::array<int, 3>> f2;
  auto mid = [&](int a, int b) {
    std::array<double, 3> m{p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]};
    const double n = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    for (double& c : m) c /= n;
    p.push_back(m);
    return static_cast<int>(p.size()) - 1;
  };
  for (const auto& tri : f) {
    const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
    f2.push_back({tri[0], a, c});
    f2.push_back({tri[1], b, a});
    f2.push_back({tri[2], c, b});
    f2.push_back({a, b, c});
  }
  std::vector<long> vi, ti;
  for (const auto& q : p) {
    vi.push_back(w.v(cx + rx * q[0], cy + ry * q[1], cz + rz * q[2]));
    // Planar projection of the leaf texture (it is isotropic noise).
    ti.push_back(w.vt(0.5 + 0.5 * q[0], 0.5 + 0.5 * (q[1] * 0.7 + q[2] * 0.3)));
  }
  for (const auto& tri : f2) w.f(vi[tri[0]], ti[tri[0]], vi[tri[1]], ti[tri[1]], vi[tri[2]], ti[tri[2]]);
}

// A hexagonal trunk (12 triangles).
void add_trunk(ObjWriter& w, double x, double y0, double z, double radius, double height) {
  long base[7], top[7], tb[7], tt[7];
  for (int k = 0; k <= 6; ++k) {
    const double a = 2 * kPi * k / 6;
    base[k] = w.v(x + radius * std::cos(a), y0 - 0.3, z + radius * std::sin(a));
    top[k] = w.v(x + radius * 0.7 * std::cos(a), y0 + height, z + radius * 0.7 * std::sin(a));
    tb[k] = w.vt(k / 6.0, 0.0);
    tt[k] = w.vt(k / 6.0, 1.0);
  }
  for (int k = 0; k < 6; ++k) {
    w.f(base[k], tb[k], base[k + 1], tb[k + 1], top[k + 1], tt[k + 1]);
    w.f(base[k], tb[k], top[k + 1], tt[k + 1], top[k], tt[k]);
  }
}


// The horizon panorama: one column per azimuth step (column 0 = north,
// clockwise), rows from top_m down to bottom_m of wall height at radius_m.
void write_panorama(const std::string& path, int W, double radius_m, double bottom_m, double top_m, unsigned seed) {
  const int H = std::max(2, W / 8);
  std::vector<float> img(static_cast<std::size_t>(W) * H * 3);
  const Rgb horizon{0.80f, 0.86f, 0.95f}, zenith{0.35f, 0.55f, 0.90f};  // SkyColours defaults
  std::vector<double> ridge(W), near_ridge(W), extra(W, -1e9);
  std::vector<int> kind(W, 0);  // 0 hills, 1 village, 2 turbine
  for (int i = 0; i < W; ++i) {
    const double a = 2 * kPi * (i + 0.5) / W;
    // Periodic noise: sample on a circle so that column W-1 meets column 0.
    ridge[i] = 70 + 160 * (0.5 + 0.5 * fbm(3 + 2.2 * std::cos(a), 3 + 2.2 * std::sin(a), 5, seed + 900));
    near_ridge[i] = 25 + 60 * (0.5 + 0.5 * fbm(9 + 4.0 * std::cos(a), 9 + 4.0 * std::sin(a), 4, seed + 950));
  }
  auto col_of = [&](double heading_deg) { return static_cast<int>(std::lround(heading_deg / 360.0 * W)) % W; };
  // A village on the near ridge around heading 62: houses and a church tower.
  for (int k = 0; k < 26; ++k) {
    const double hd = 58 + 8.5 * hash01(k, 1, seed), width = 0.25 + 0.35 * hash01(k, 2, seed);
    const double height = 12 + 14 * hash01(k, 3, seed);
    for (int i = col_of(hd); i <= col_of(hd + width); ++i) {
      const int c = (i + W) % W;
      extra[c] = std::max(extra[c], near_ridge[c] + height);
      kind[c] = 1;
    }
  }
  for (int i = col_of(62.2); i <= col_of(62.45); ++i) extra[i % W] = near_ridge[i % W] + 60, kind[i % W] = 1;
  // A wind farm on the far ridge, headings 200..222: towers with three blades.
  struct Turbine {
    double heading, hub_m, rotor_m, phase;
  };
  std::vector<Turbine> turbines;
  for (int k = 0; k < 5; ++k) turbines.push_back({200 + 5.5 * k, 170 + 20 * hash01(k, 5, seed), 70, 2 * kPi * hash01(k, 6, seed)});

  for (int j = 0; j < H; ++j) {
    const double h = top_m - (j + 0.5) / H * (top_m - bottom_m);
    const double el = std::atan2(h, radius_m);
    const float t = static_cast<float>(std::max(0.0, std::sin(el)));
    const Rgb sky{horizon.r + (zenith.r - horizon.r) * t, horizon.g + (zenith.g - horizon.g) * t,
                  horizon.b + (zenith.b - horizon.b) * t};
    for (int i = 0; i < W; ++i) {
      const double a = 2 * kPi * (i + 0.5) / W;
      Rgb c = sky;
      const double haze_far = 0.55, haze_near = 0.3;
      if (h < 0) {  // fields below the horizon line, fading into haze
        const double n = 0.5 + 0.5 * fbm(60 * std::cos(a) + 7, 60 * std::sin(a) + h / 3, 3, seed + 990);
        const double k = 0.5 + 0.5 * (h - bottom_m) / (-bottom_m);
        c = {static_cast<float>(0.38 + 0.12 * n), static_cast<float>(0.45 + 0.10 * n), static_cast<float>(0.26 + 0.05 * n)};
        const float mix = static_cast<float>(0.35 * k);
        c = {c.r + (horizon.r - c.r) * mix, c.g + (horizon.g - c.g) * mix, c.b + (horizon.b - c.b) * mix};
      } else if (h < near_ridge[i] || h < extra[i]) {
        if (kind[i] == 1 && h < extra[i] && h >= near_ridge[i]) {
          const double roof = hash01(i / 3, 9, seed);
          c = roof < 0.5 ? Rgb{0.62f, 0.30f, 0.24f} : Rgb{0.78f, 0.75f, 0.70f};  // roofs, walls
        } else {
          const double n = 0.5 + 0.5 * fbm(40 * std::cos(a) + 1, 40 * std::sin(a) + h / 5, 3, seed + 970);
          c = {static_cast<float>(0.22 + 0.10 * n), static_cast<float>(0.36 + 0.10 * n), static_cast<float>(0.18 + 0.05 * n)};
        }
        const float mix = static_cast<float>(haze_near);
        c = {c.r + (horizon.r - c.r) * mix, c.g + (horizon.g - c.g) * mix, c.b + (horizon.b - c.b) * mix};
      } else if (h < ridge[i]) {  // the far hills: forest, bluish with distance
        const double n = 0.5 + 0.5 * fbm(25 * std::cos(a) + 5, 25 * std::sin(a) + h / 8, 3, seed + 960);
        c = {static_cast<float>(0.20 + 0.08 * n), static_cast<float>(0.30 + 0.08 * n), static_cast<float>(0.22 + 0.05 * n)};
        const float mix = static_cast<float>(haze_far);
        c = {c.r + (horizon.r - c.r) * mix, c.g + (horizon.g - c.g) * mix, c.b + (horizon.b - c.b) * mix};
      }
      // Wind turbines (drawn over everything): white tower and blades.
      const double hd = 360.0 * (i + 0.5) / W;
      for (const auto& tb : turbines) {
        const double dx = (hd - tb.heading) * kPi / 180 * radius_m;  // metres along the wall
        if (std::fabs(dx) > tb.rotor_m + 3) continue;
        const double dy = h - (tb.hub_m + 60);  // hub: hub_m above the ridge foot (60 m)
        bool on = std::fabs(dx) < 2.5 && h > 40 && h < tb.hub_m + 60;  // tower
        for (int b = 0; b < 3 && !on; ++b) {
          const double ang = tb.phase + b * 2 * kPi / 3;
          const double ux = std::cos(ang), uy = std::sin(ang);
          const double along = dx * ux + dy * uy, across = std::fabs(-dx * uy + dy * ux);
          on = along > 0 && along < tb.rotor_m && across < 2.2 * (1 - 0.6 * along / tb.rotor_m);
        }
        if (on) c = {0.93f, 0.93f, 0.94f};
      }
      float* px = &img[(static_cast<std::size_t>(j) * W + i) * 3];
      px[0] = c.r, px[1] = c.g, px[2] = c.b;
    }
  }
  write_texture(path, W, H, img);
}
}  // namespace

double demo_ground_height_m(double x, double z, unsigned seed) {
  // Broad hills plus smaller undulations; the centre is a gentle slope.
  double h = 12 * fbm(x / 260.0, z / 260.0, 3, seed) + 2.5 * fbm(x / 40.0, z / 40.0, 3, seed + 17);
  h += 9 * std::exp(-((x - 280) * (x - 280) + (z + 180) * (z + 180)) / (2 * 130.0 * 130.0));
  h += 6 * std::exp(-((x + 320) * (x + 320) + (z - 250) * (z - 250)) / (2 * 110.0 * 110.0));
  return h;
}

DemoSceneInfo write_demo_scene(const std::string& dir, const DemoSceneOptions& o) {
  if (o.triangles < kMinDemoTriangles || o.triangles > kMaxDemoTriangles)
    throw InputError("", 0, "triangles", "must be in [10000, 50000000]");
  if (o.texture_px < 16 || o.texture_px > 16384) throw InputError("", 0, "texture_px", "must be in [16, 16384]");
  std::filesystem::create_directories(dir);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0, 1);

  ObjWriter w;
  w.text.reserve(static_cast<std::size_t>(o.triangles) * 70);
  w.text += "# beeview demo scene (procedural; x east, y up, z south, metres)\nmtllib scene.mtl\n";

  // Trees and bushes first (their triangle count is fixed), then the terrain.
  const double half = o.size_m / 2;
  struct Plant {
    double x, z, scale;
    bool tree;
  };
  std::vector<Plant> plants;
  auto place = [&](int count, bool tree, double rmin, double rmax) {
    for (int i = 0; i < count; ++i) {
      double x, z;
      do {
        const double r = rmin + (rmax - rmin) * std::sqrt(uni(rng)), a = 2 * kPi * uni(rng);
        x = r * std::cos(a);
        z = r * std::sin(a);
      } while (std::fabs(x) > half - 20 || std::fabs(z) > half - 20);
      plants.push_back({x, z, 0.7 + 0.6 * uni(rng), tree});
    }
  };
  // Plants take at most ~5 % of the triangles (a tree has 92, a bush 80).
  const int trees = static_cast<int>(std::min<long>(o.trees, o.triangles / 20 * 55 / 100 / 92));
  const int bushes = static_cast<int>(std::min<long>(o.bushes, o.triangles / 20 * 45 / 100 / 80));
  // A few plants near the centre (the default viewpoint), the rest anywhere.
  place(trees / 10, true, 25, 120);
  place(bushes / 10, false, 10, 80);
  place(trees - trees / 10, true, 40, half * 1.4);
  place(bushes - bushes / 10, false, 30, half * 1.4);

  w.text += "usemtl bark\n";
  for (const auto& p : plants)
    if (p.tree) add_trunk(w, p.x, demo_ground_height_m(p.x, p.z, o.seed), p.z, 0.25 * p.scale, 6 * p.scale);
  w.text += "usemtl leaves\n";
  for (const auto& p : plants) {
    const double g = demo_ground_height_m(p.x, p.z, o.seed);
    if (p.tree)
      add_crown(w, p.x, g + 6 * p.scale + 2.5 * p.scale, p.z, 3.5 * p.scale, 4.0 * p.scale, 3.5 * p.scale);
    else
      add_crown(w, p.x, g + 0.6 * p.scale, p.z, 1.3 * p.scale, 0.9 * p.scale, 1.3 * p.scale);
  }

  // Terrain: a G x G grid of cells, two triangles each.
  const long plant_tris = w.triangles;
  const int G = std::max(8, static_cast<int>(std::sqrt(std::max(1L, o.triangles - plant_tris) / 2.0)));
  const long first_v = w.vertex_count + 1, first_t = w.uv_count + 1;
  for (int j = 0; j <= G; ++j)
    for (int i = 0; i <= G; ++i) {
      const double x = -half + o.size_m * i / G, z = -half + o.size_m * j / G;
      w.v(x, demo_ground_height_m(x, z, o.seed), z);
    }
  for (int j = 0; j <= G; ++j)
    for (int i = 0; i <= G; ++i) w.vt(static_cast<double>(i) / G, 1.0 - static_cast<double>(j) / G);  // north (-z) at the top
  w.text += "usemtl ground\n";
  for (int j = 0; j < G; ++j)
    for (int i = 0; i < G; ++i) {
      const long a = static_cast<long>(j) * (G + 1) + i, b = a + 1, c = a + (G + 1), d = c + 1;
      w.f(first_v + a, first_t + a, first_v + c, first_t + c, first_v + b, first_t + b);
      w.f(first_v + b, first_t + b, first_v + c, first_t + c, first_v + d, first_t + d);
    }

  // Textures.
  const int n = o.texture_px;
  std::vector<float> ground(static_cast<std::size_t>(n) * n * 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -half + o.size_m * (i + 0.5) / n, z = -half + o.size_m * (j + 0.5) / n;
      std::uint8_t c[3];
      ground_colour(x, z, o.seed, c);
      for (int k = 0; k < 3; ++k) ground[(static_cast<std::size_t>(j) * n + i) * 3 + k] = c[k] / 255.0f;
    }
  const int lt = 256;
  std::vector<float> leaves(lt * lt * 3), bark(64 * 256 * 3);
  for (int j = 0; j < lt; ++j)
    for (int i = 0; i < lt; ++i) {
      const double v = 0.5 + 0.5 * fbm(i / 6.0, j / 6.0, 4, o.seed + 300);
      float* px = &leaves[(j * lt + i) * 3];
      px[0] = static_cast<float>(0.10 + 0.15 * v);
      px[1] = static_cast<float>(0.28 + 0.25 * v);
      px[2] = static_cast<float>(0.08 + 0.08 * v);
    }
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 64; ++i) {
      const double v = 0.5 + 0.5 * fbm(i / 3.0, j / 12.0, 3, o.seed + 400);
      float* px = &bark[(j * 64 + i) * 3];
      px[0] = static_cast<float>(0.25 + 0.15 * v);
      px[1] = static_cast<float>(0.18 + 0.10 * v);
      px[2] = static_cast<float>(0.12 + 0.06 * v);
    }
  write_texture(dir + "/ground.jpg", n, n, ground);
  write_texture(dir + "/leaves.png", lt, lt, leaves);
  write_texture(dir + "/bark.png", 64, 256, bark);

  write_file_atomic(dir + "/scene.mtl",
                    "# beeview demo scene materials\n"
                    "newmtl ground\nKd 0.5 0.6 0.3\nmap_Kd ground.jpg\n\n"
                    "newmtl leaves\nKd 0.2 0.4 0.1\nmap_Kd leaves.png\n\n"
                    "newmtl bark\nKd 0.3 0.2 0.15\nmap_Kd bark.png\n");
  // The horizon: a cylinder of 2 km radius around the centre, 460 m of wall
  // (from 60 m below to 400 m above the centre's ground level); its hills
  // stand for the ridges several kilometres away.
  const double ground0 = demo_ground_height_m(0, 0, o.seed);
  write_panorama(dir + "/panorama.jpg", std::max(64, o.panorama_width_px), 2000, -60, 400, o.seed);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\n  \"panorama\": \"panorama.jpg\",\n  \"centre_m\": [0, %.3f, 0],\n  \"radius_m\": 2000,\n"
                "  \"bottom_m\": -60,\n  \"top_m\": 400,\n  \"heading_deg\": 0\n}\n",
                ground0);
  write_file_atomic(dir + "/scene.skydome.json", buf);
  write_file_atomic(dir + "/scene.georef.json", kDemoGeoreferenceJson);
  write_file_atomic(dir + "/scene.obj", w.text);
  return {dir + "/scene.obj", w.triangles, G};
}

const char* const kDemoGeoreferenceJson =
    "{\n  \"origin\": {\"lat_deg\": 50.8153, \"lon_deg\": 8.8782, \"height_m\": 245.0},\n"
    "  \"axes\": {\"x\": \"east\", \"y\": \"up\", \"z\": \"south\"},\n"
    "  \"radar\": {\"lat_deg\": 50.8153, \"lon_deg\": 8.8782, \"height_m\": 245.0}\n}\n";

}  // namespace beeview::render
