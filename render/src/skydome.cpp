#include "beeview/render/skydome.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"
#include "sky_packet.h"

namespace beeview::render {

#if defined(__x86_64__)
unsigned sky_shade16_avx512(const detail::SkyPacketParams& p, bool sky_image, const float* dx, const float* dy,
                            const float* dz, const float* w, const detail::SkyLevel& l0, const detail::SkyLevel& l1,
                            float f, float* w_sky, float* acc_r, float* acc_g, float* acc_b);
#endif

namespace {
constexpr float kTwoPi = 6.28318530717958647692f;
inline float dot3(const float* a, float x, float y, float z) { return a[0] * x + a[1] * y + a[2] * z; }

// atan2 to ~1e-5 rad (0.0006 degrees: 1/50 of a pixel of a 12000-pixel
// panorama), without a libm call.
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::fmax(ax, ay), mn = std::fmin(ax, ay);
  if (mx == 0) return 0;
  const float a = mn / mx, s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  if (ay > ax) r = 1.57079632679f - r;
  if (x < 0) r = 3.14159265359f - r;
  return y < 0 ? -r : r;
}
}  // namespace

Skydome::Skydome(Texture panorama, const Eigen::Vector3d& centre, double radius, double bottom, double top,
                 double heading0, const Eigen::Vector3d& up, const Eigen::Vector3d& north, SkyColours sky,
                 std::optional<Texture> sky_image)
    : panorama_(std::move(panorama)),
      centre_(centre),
      radius_(radius),
      bottom_(bottom),
      top_(top),
      heading0_(heading0),
      sky_(sky),
      sky_image_(std::move(sky_image)) {
  if (!centre.allFinite()) throw InputError("", 0, "skydome.centre", "must be finite");
  if (!std::isfinite(radius) || !(radius > 0)) throw InputError("", 0, "skydome.radius_m", "must be positive");
  if (!std::isfinite(bottom) || !std::isfinite(top) || !(top > bottom))
    throw InputError("", 0, "skydome.top_m", "must be above bottom_m");
  if (!std::isfinite(heading0)) throw InputError("", 0, "skydome.heading_deg", "must be finite");
  if (panorama_.width() < 2 || panorama_.height() < 2)
    throw InputError("", 0, "skydome.panorama", "must be at least 2 x 2 pixels");
  // The sky kernels read RGBA words (sky_packet.h); packed textures are for orthophotos.
  if (panorama_.packed() || (sky_image_ && sky_image_->packed()))
    throw std::invalid_argument("Skydome: panoramas and sky images must not be packed textures");
  panorama_.build_mipmaps();  // for filtered lookups (+1/3 of the panorama's memory)
  if (!up.allFinite() || !north.allFinite() || !(up.norm() > 0))
    throw InputError("", 0, "skydome", "up and north must be finite, non-zero vectors");
  const Eigen::Vector3d u = up.normalized();
  const Eigen::Vector3d horizontal_north = north - north.dot(u) * u;
  if (!(horizontal_north.norm() > 1e-9 * north.norm()))
    throw InputError("", 0, "skydome", "north must not be parallel to up");
  const Eigen::Vector3d n = horizontal_north.normalized();
  const Eigen::Vector3d e = n.cross(u);  // ENU: east = north x up
  for (int k = 0; k < 3; ++k) {
    up_[k] = static_cast<float>(u[k]);
    north_[k] = static_cast<float>(n[k]);
    east_[k] = static_cast<float>(e[k]);
  }
}

Skydome Skydome::sky_only(Texture sky_image, Rgb below_horizon, const Eigen::Vector3d& up,
                          const Eigen::Vector3d& north) {
  // The wall between 2e30 and 1e30 m below the centre: a ray from within 1e9 m
  // (kMaxCoordinate_m) that meets the 1 m cylinder leaves it within 1e6 m
  // (rays within 1e-6 of the axis count as vertical), far above the wall.
  SkyColours colours;
  colours.ground = below_horizon;
  return Skydome(Texture(2, 2, std::vector<std::uint8_t>(12, 0)), Eigen::Vector3d::Zero(), 1.0, -2e30, -1e30, 0.0,
                 up, north, colours, std::move(sky_image));
}

Rgb Skydome::sky(float du, float dn, float de) const {
  const float len = std::sqrt(du * du + dn * dn + de * de);
  const float s = du / len;  // sin(elevation)
  if (sky_image_) {
    float heading = std::atan2(de, dn) / kTwoPi * 360.0f;
    const float u = (heading - static_cast<float>(heading0_)) / 360.0f;
    const float elev = std::asin(std::fmin(1.0f, std::fmax(-1.0f, s)));
    const float H = static_cast<float>(sky_image_->height());
    // Zenith at the top row (v = 1), kept half a texel inside: repeat wraps only horizontally.
    const float v = std::fmin(std::fmax(0.5f + elev / 3.14159265f, 0.5f / H), 1.0f - 0.5f / H);
    return sky_image_->sample(u, v, TextureFilter::Bilinear, TextureWrap::Repeat);
  }
  const float t = std::fmax(0.0f, s);
  return {sky_.horizon.r + (sky_.zenith.r - sky_.horizon.r) * t, sky_.horizon.g + (sky_.zenith.g - sky_.horizon.g) * t,
          sky_.horizon.b + (sky_.zenith.b - sky_.horizon.b) * t};
}

Rgb Skydome::colour_from(const float o[3], float dx, float dy, float dz) const {
  // Components along up / north / east of the origin (relative to the centre) and direction.
  const float ou = dot3(up_, o[0], o[1], o[2]), on = dot3(north_, o[0], o[1], o[2]), oe = dot3(east_, o[0], o[1], o[2]);
  const float du = dot3(up_, dx, dy, dz), dn = dot3(north_, dx, dy, dz), de = dot3(east_, dx, dy, dz);
  const float a = dn * dn + de * de;
  if (!(a > 1e-12f * (a + du * du))) return du > 0 ? sky(du, dn, de) : sky_.ground;  // vertical ray
  const float b = on * dn + oe * de;
  const float c = on * on + oe * oe - static_cast<float>(radius_ * radius_);
  const float disc = b * b - a * c;
  if (disc < 0) return du > 0 ? sky(du, dn, de) : sky_.ground;  // outside, passing by
  const float t = (-b + std::sqrt(disc)) / a;  // the far (exit) intersection
  if (!(t > 0)) return du > 0 ? sky(du, dn, de) : sky_.ground;
  const float h = ou + t * du;
  if (h > static_cast<float>(top_)) return du > 0 ? sky(du, dn, de) : sky_.ground;  // (a viewer above the wall)
  if (h < static_cast<float>(bottom_)) return sky_.ground;
  const float pn = on + t * dn, pe = oe + t * de;
  const float heading = fast_atan2(pe, pn) * (360.0f / kTwoPi);
  const float u = (heading - static_cast<float>(heading0_)) * (1.0f / 360.0f);
  // Rows: top (v = 1) to bottom (v = 0); keep v half a texel inside so the
  // repeat mode only wraps horizontally (the panorama's seam).
  const float H = static_cast<float>(panorama_.height());
  float v = (h - static_cast<float>(bottom_)) / static_cast<float>(top_ - bottom_);
  v = std::fmin(std::fmax(v, 0.5f / H), 1.0f - 0.5f / H);
  return panorama_.sample(u, v, TextureFilter::Bilinear, TextureWrap::Repeat);
}

static_assert(sizeof(detail::SkyPacketParams) <= sizeof(Skydome::PacketParams), "PacketParams too small");

Skydome::PacketParams Skydome::packet_params(const float o[3]) const {
  PacketParams out{};
  detail::SkyPacketParams p{};
  for (int k = 0; k < 3; ++k) {
    p.up[k] = up_[k], p.north[k] = north_[k], p.east[k] = east_[k];
  }
  p.ou = dot3(up_, o[0], o[1], o[2]);
  p.on = dot3(north_, o[0], o[1], o[2]);
  p.oe = dot3(east_, o[0], o[1], o[2]);
  p.c = p.on * p.on + p.oe * p.oe - static_cast<float>(radius_ * radius_);
  p.top = static_cast<float>(top_);
  p.bottom = static_cast<float>(bottom_);
  p.inv_height = 1.0f / (p.top - p.bottom);
  const float H = static_cast<float>(panorama_.height());
  p.v_min = 0.5f / H;
  p.v_max = 1.0f - 0.5f / H;
  p.heading0_turns = static_cast<float>(heading0_ / 360.0);
  const Rgb* c[3] = {&sky_.horizon, &sky_.zenith, &sky_.ground};
  float* d[3] = {p.horizon, p.zenith, p.ground};
  for (int k = 0; k < 3; ++k) d[k][0] = c[k]->r, d[k][1] = c[k]->g, d[k][2] = c[k]->b;
  std::memcpy(out.data, &p, sizeof p);
  return out;
}

void Skydome::wall_levels(float lod, int& level0, int& level1, float& fraction) const {
  const int top = panorama_.levels() - 1;
  level0 = lod > 0 ? std::min(static_cast<int>(lod), top) : 0;
  level1 = std::min(level0 + 1, top);
  fraction = (lod > 0 && level0 < top) ? lod - static_cast<float>(level0) : 0.0f;
}

unsigned Skydome::shade16(const PacketParams& params, const float* dx, const float* dy, const float* dz,
                          const float* w, float* acc_r, float* acc_g, float* acc_b, float lod) const {
  detail::SkyPacketParams p;
  std::memcpy(&p, params.data, sizeof p);
  const bool image = sky_image_.has_value();
  alignas(64) float w_sky[16];
  unsigned wall = 0;
  int k0, k1;
  float f;
  wall_levels(lod, k0, k1, f);
  auto level = [&](int k) { return detail::level_view(panorama_.level(k)); };
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) {
    wall = sky_shade16_avx512(p, image, dx, dy, dz, w, level(k0), level(k1), f, w_sky, acc_r, acc_g, acc_b);
  } else
#endif
  {
    alignas(64) float u[16], v[16], ww[16], lods[16], ground[16];
    detail::sky_packet16(p, image, dx, dy, dz, w, u, v, ww, w_sky, ground, acc_r, acc_g, acc_b);
    for (int l = 0; l < 16; ++l) {
      wall |= static_cast<unsigned>(ww[l] > 0) << l;
      wall |= static_cast<unsigned>(ground[l] > 0) << (16 + l);
      lods[l] = lod;
    }
    if (wall & 0xFFFFu) panorama_.accumulate16_lod(u, v, lods, ww, TextureWrap::Repeat, acc_r, acc_g, acc_b);
  }
  if (image)
    for (int l = 0; l < 16; ++l)
      if (w_sky[l] > 0) {
        const float du = dot3(up_, dx[l], dy[l], dz[l]), dn = dot3(north_, dx[l], dy[l], dz[l]),
                    de = dot3(east_, dx[l], dy[l], dz[l]);
        const Rgb col = sky(du, dn, de);
        acc_r[l] += w_sky[l] * col.r, acc_g[l] += w_sky[l] * col.g, acc_b[l] += w_sky[l] * col.b;
      }
  return wall;
}

Rgb Skydome::colour(const Eigen::Vector3d& origin, const Eigen::Vector3d& d) const {
  if (!origin.allFinite() || !d.allFinite() || !(d.norm() > 0)) return {0, 0, 0};
  const Eigen::Vector3d o = origin - centre_;
  const float of[3] = {static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())};
  const Eigen::Vector3d n = d.normalized();
  return colour_from(of, static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()));
}

Skydome load_skydome(const std::string& path, const Eigen::Vector3d& up, const Eigen::Vector3d& north) {
  const JsonReader doc = JsonReader::load(path);
  // Unknown keys are errors, as in every input file (docs/renderer.md).
  const JsonObject root = doc.root({"panorama", "sky_image", "centre_m", "radius_m", "bottom_m", "top_m", "heading_deg"},
                                   "a skydome file");
  const std::vector<double> c = root.numbers("centre_m", 3, {}, "list [x, y, z] of scene metres");
  const Eigen::Vector3d centre(c[0], c[1], c[2]);
  // The numbers first (cheap, and their errors should not wait for an image).
  const double radius_m = root.number("radius_m", JsonRange::above(0));
  const double bottom_m = root.number("bottom_m"), top_m = root.number("top_m");
  const double heading_deg = root.number("heading_deg");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto image = [&](const char* key) {
    const std::string name = root.string(key);
    try {
      return Texture::load((base / name).string());
    } catch (const InputError& e) {
      root.fail(key, e.what());
    }
  };
  std::optional<Texture> sky_image;
  if (root.has("sky_image")) sky_image = image("sky_image");
  Texture panorama = image("panorama");
  try {
    return Skydome(std::move(panorama), centre, radius_m, bottom_m, top_m, heading_deg, up, north, SkyColours{},
                   std::move(sky_image));
  } catch (const InputError& e) {
    // The constructor names its arguments "skydome.top_m", "skydome.centre"; the file's keys are "top_m", "centre_m".
    std::string field = e.field();
    if (field.rfind("skydome.", 0) == 0) field.erase(0, 8);
    if (field == "centre") field = "centre_m";
    doc.fail(field, e.reason());
  }
}

}  // namespace beeview::render
