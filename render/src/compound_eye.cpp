#include "beeview/render/compound_eye.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numeric>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/eyemodel/eye_metrics.h"
#include "beeview/render/directions.h"

namespace beeview::render {
namespace {
// Ray origins and eye offsets: an eye larger than this is a unit mistake
// (and would leave the float range of the ray kernel).
constexpr double kMaxEyeExtent_m = 1000.0;

void check_acceptance(double acceptance_deg, const std::string& where) {
  if (!std::isfinite(acceptance_deg) || !(acceptance_deg > 0) || !(acceptance_deg < 180))
    throw InputError("", 0, "acceptance_deg", (where.empty() ? "" : where + ": ") + "must be in (0, 180) degrees");
}

// x wrapped into (-180, 180].
double wrap180(double x) { return x - 360.0 * std::ceil((x - 180.0) / 360.0); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  return (*std::max_element(v.begin(), v.begin() + m) + hi) / 2;
}
}  // namespace

EyeLayout parse_eye_layout(const std::string& name) {
  if (name == "rows") return EyeLayout::Rows;
  if (name == "panels") return EyeLayout::Panels;
  throw InputError("", 0, "eye_layout", "unknown layout '" + name + "' (expected rows or panels)");
}

// The Panels layout for one ommatidium size s.
struct CompoundEye::Panels {
  int s = 0;
  double px_per_deg = 1;
  double top_deg = 90;                // elevation of the image's top edge
  int width = 0, height = 0;
  std::array<double, 2> centre_deg{};  // central azimuth of each eye's projection
  std::array<double, 2> left_deg{};    // projected x (degrees) of each panel's left edge
  std::array<int, 2> x0{}, w{};        // each panel's first column and width
  std::vector<std::int32_t> owner;     // per pixel: index (left eye first) of the ommatidium painted, -1 = black
};

struct CompoundEye::Cache {
  std::mutex mutex;
  std::array<std::vector<double>, 2> spacing_deg;  // mean angle to the 6 nearest neighbours
  std::array<std::vector<double>, 2> reach_deg;    // angle to the farthest of them
  std::array<std::vector<std::array<std::uint32_t, 6>>, 2> neighbours;  // their indices (self-padded)
  std::array<bool, 2> have_spacing{false, false};
  std::vector<std::unique_ptr<Panels>> panels;  // one per s used (stable addresses)
};

CompoundEye::CompoundEye(const std::vector<eye::Direction>& right, double acceptance_deg)
    : has_rows_(true), layout_(EyeLayout::Rows), cache_(std::make_shared<Cache>()) {
  if (right.empty()) throw InputError("", 0, "ommatidia", "the eye has no ommatidia");
  check_acceptance(acceptance_deg, "");
  for (const auto& d : right)
    if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg) || std::fabs(d.elevation_deg) > 90)
      throw InputError("", 0, "ommatidia", "non-finite or out-of-range direction");

  // Rows: sort by elevation, a new row where the elevation changes by > 1e-9.
  std::vector<std::size_t> order(right.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return right[a].elevation_deg < right[b].elevation_deg; });
  std::vector<int> row_of(right.size());
  std::vector<double> row_e;
  for (std::size_t i : order) {
    if (row_e.empty() || right[i].elevation_deg - row_e.back() > 1e-9) row_e.push_back(right[i].elevation_deg);
    row_of[i] = static_cast<int>(row_e.size()) - 1;
  }
  // Row 0 is the one nearest the equator (ties: the upper one).
  std::size_t zero = 0;
  for (std::size_t r = 1; r < row_e.size(); ++r)
    if (std::fabs(row_e[r]) < std::fabs(row_e[zero]) ||
        (std::fabs(row_e[r]) == std::fabs(row_e[zero]) && row_e[r] > row_e[zero]))
      zero = r;

  // Columns: within a row, a >= 0 ascending from 0, a < 0 descending from -1.
  std::vector<std::vector<std::size_t>> rows(row_e.size());
  for (std::size_t i = 0; i < right.size(); ++i) rows[row_of[i]].push_back(i);
  std::vector<int> column(right.size());
  for (auto& members : rows) {
    std::vector<std::size_t> pos, neg;
    for (std::size_t i : members) (right[i].azimuth_deg >= 0 ? pos : neg).push_back(i);
    std::sort(pos.begin(), pos.end(), [&](auto a, auto b) { return right[a].azimuth_deg < right[b].azimuth_deg; });
    std::sort(neg.begin(), neg.end(), [&](auto a, auto b) { return right[a].azimuth_deg > right[b].azimuth_deg; });
    for (std::size_t k = 0; k < pos.size(); ++k) column[pos[k]] = static_cast<int>(k);
    for (std::size_t k = 0; k < neg.size(); ++k) column[neg[k]] = -1 - static_cast<int>(k);
  }

  x_min_ = y_min_ = 1 << 30;
  x_max_ = y_max_ = -(1 << 30);
  for (std::size_t i = 0; i < right.size(); ++i) {
    const int row = row_of[i] - static_cast<int>(zero);
    EyeOmmatidium o{right[i].azimuth_deg, right[i].elevation_deg, acceptance_deg, row, column[i]};
    eyes_[1].push_back(o);
    o.azimuth_deg = -o.azimuth_deg;  // the left eye is the mirror image
    o.column = -o.column;
    eyes_[0].push_back(o);
    x_min_ = std::min(x_min_, column[i]);
    x_max_ = std::max(x_max_, column[i]);
    y_min_ = std::min(y_min_, row);
    y_max_ = std::max(y_max_, row);
  }
}

CompoundEye CompoundEye::from_eye_file(const std::vector<eye::EyeFileOmmatidium>& records, double scale_m_per_mm,
                                       const std::string& label) {
  if (!std::isfinite(scale_m_per_mm) || !(scale_m_per_mm > 0))
    throw InputError(label, 0, "scale_m_per_mm", "must be a finite number > 0 (metres per file unit)");
  CompoundEye out;
  out.cache_ = std::make_shared<Cache>();
  out.has_rows_ = false;
  out.layout_ = EyeLayout::Panels;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& r = records[k];
    const int line = r.line;
    const std::string where = line > 0 ? "" : "record " + std::to_string(k + 1) + ": ";
    const Eigen::Vector3d p(r.position_mm[0], r.position_mm[1], r.position_mm[2]);
    const Eigen::Vector3d axis(r.direction[0], r.direction[1], r.direction[2]);
    if (!p.allFinite()) throw InputError(label, line, "position", where + "not finite");
    const double len = axis.norm();
    if (!std::isfinite(len) || !(len > 1e-9)) throw InputError(label, line, "axis", where + "zero-length or non-finite axis");
    if (!std::isfinite(r.acceptance_rad) || !(r.acceptance_rad > 0) || !(r.acceptance_rad < kPi))
      throw InputError(label, line, "acceptance_rad", where + "must be in (0, pi) radians");
    if (!std::isfinite(r.focal_offset_mm) || r.focal_offset_mm < 0)
      throw InputError(label, line, "focal_offset", where + "must be a finite number >= 0");
    if (p.x() == 0)
      throw InputError(label, line, "position_x",
                       where + "lens at x = 0: cannot assign it to the left (x < 0) or the right eye (x > 0)");
    const Eigen::Vector3d d = axis / len;
    EyeOmmatidium o{0, 0, r.acceptance_rad / kDegToRad, 0, 0, scale_m_per_mm * (p - r.focal_offset_mm * d)};
    angles_from_direction(d, o.azimuth_deg, o.elevation_deg);
    if (!o.origin_m.allFinite() || o.origin_m.cwiseAbs().maxCoeff() > kMaxEyeExtent_m)
      throw InputError(label, line, "position", where + "ray origin more than 1000 m from the head (check the scale)");
    out.eyes_[p.x() < 0 ? 0 : 1].push_back(o);
  }
  if (out.eyes_[0].empty()) throw InputError(label, 0, "position_x", "no ommatidia with x < 0: the left eye is missing");
  if (out.eyes_[1].empty()) throw InputError(label, 0, "position_x", "no ommatidia with x > 0: the right eye is missing");
  out.finish_origins();
  return out;
}

void CompoundEye::finish_origins() {
  has_origins_ = false;
  for (const auto& e : eyes_)
    for (const auto& o : e) has_origins_ = has_origins_ || !o.origin_m.isZero(0);
}

void CompoundEye::set_offset_m(int eye, const Eigen::Vector3d& offset) {
  if (!offset.allFinite()) throw InputError("", 0, "eye_offset", "must be three finite numbers");
  if (offset.cwiseAbs().maxCoeff() > kMaxEyeExtent_m)
    throw InputError("", 0, "eye_offset", "must be within 1000 m of the head centre");
  offsets_[eye] = offset;
}

Eigen::Vector3d CompoundEye::direction(int eye, std::size_t index) const {
  const EyeOmmatidium& o = eyes_[eye][index];
  return direction_from_angles(o.azimuth_deg, o.elevation_deg);
}

namespace {
// The unit viewing directions of one eye, for DirectionIndex.
std::vector<std::array<double, 3>> unit_vectors_of(const CompoundEye& c, int eye) {
  std::vector<std::array<double, 3>> v;
  v.reserve(c.ommatidia(eye).size());
  for (std::size_t i = 0; i < c.ommatidia(eye).size(); ++i) {
    const Eigen::Vector3d d = c.direction(eye, i).normalized();
    v.push_back({d.x(), d.y(), d.z()});
  }
  return v;
}
}  // namespace

Eigen::Vector3d CompoundEye::ray_origin_m(int eye, std::size_t index, const Pose& pose) const {
  return pose.position() + pose.rotation() * (offsets_[eye] + eyes_[eye][index].origin_m);
}

void CompoundEye::set_acceptance_deg(int eye, std::size_t index, double acceptance_deg) {
  check_acceptance(acceptance_deg, "eye " + std::to_string(eye) + ", ommatidium " + std::to_string(index));
  eyes_[eye][index].acceptance_deg = acceptance_deg;
}

void CompoundEye::set_acceptance_deg(double acceptance_deg) {
  check_acceptance(acceptance_deg, "");
  for (auto& e : eyes_)
    for (auto& o : e) o.acceptance_deg = acceptance_deg;
}

const std::vector<double>& CompoundEye::interommatidial_angles_deg(int eye) const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  if (!cache_->have_spacing[eye]) {
    const std::size_t n = eyes_[eye].size();
    if (n < 2)
      throw InputError("", 0, "ommatidia",
                       std::string(eye == 0 ? "left" : "right") +
                           " eye: interommatidial angles need at least 2 ommatidia in an eye");
    const DirectionIndex index(unit_vectors_of(*this, eye));
    std::vector<double> mean(n), reach(n);
    std::vector<std::array<std::uint32_t, 6>> near(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto nn = index.k_nearest(index.vector(i), 6, i);  // never empty: n >= 2
      double sum = 0, far = 0;
      near[i].fill(static_cast<std::uint32_t>(i));
      for (std::size_t k = 0; k < nn.size(); ++k) near[i][k] = static_cast<std::uint32_t>(nn[k].first);
      for (const auto& [j, angle_deg] : nn) sum += angle_deg, far = std::max(far, angle_deg);
      mean[i] = sum / static_cast<double>(nn.size());
      reach[i] = far;
    }
    cache_->spacing_deg[eye] = std::move(mean);
    cache_->reach_deg[eye] = std::move(reach);
    cache_->neighbours[eye] = std::move(near);
    cache_->have_spacing[eye] = true;
  }
  return cache_->spacing_deg[eye];
}

const std::vector<std::array<std::uint32_t, 6>>& CompoundEye::neighbours(int eye) const {
  interommatidial_angles_deg(eye);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  return cache_->neighbours[eye];
}

void CompoundEye::set_layout(EyeLayout layout) {
  if (layout == EyeLayout::Rows && !has_rows_)
    throw InputError("", 0, "eye_layout", "the rows layout needs a zone-model eye (this eye has no rows); use panels");
  layout_ = layout;
}

const CompoundEye::Panels& CompoundEye::panels(int s) const {
  // Interommatidial angles first (they take the lock themselves).
  for (int e = 0; e < 2; ++e)
    if (eyes_[e].size() > 1) interommatidial_angles_deg(e);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  for (const auto& p : cache_->panels)
    if (p->s == s) return *p;

  auto p = std::make_unique<Panels>();
  p->s = s;
  // Each ommatidium's spacing and cut-off (an eye with one ommatidium: its acceptance angle).
  std::array<std::vector<double>, 2> own, cutoff;
  std::vector<double> all;
  for (int e = 0; e < 2; ++e) {
    const bool have = cache_->have_spacing[e];
    for (std::size_t i = 0; i < eyes_[e].size(); ++i) {
      own[e].push_back(have ? cache_->spacing_deg[e][i] : eyes_[e][i].acceptance_deg);
      cutoff[e].push_back(kPanelCutoff * (have ? cache_->reach_deg[e][i] : eyes_[e][i].acceptance_deg));
    }
    all.insert(all.end(), own[e].begin(), own[e].end());
  }
  double typical = median(all);
  if (!(typical > 1e-6)) typical = std::max(1e-6, eyes_[1].empty() ? 1.0 : eyes_[1][0].acceptance_deg);

  // Extent of each eye in the sinusoidal projection about the eye's central
  // azimuth a_c (that of its mean direction): x = (a - a_c) cos e, y = e.
  std::array<double, 2> x_lo{}, x_hi{}, margin{}, worst{};
  double e_hi = -90, e_lo = 90;
  for (int e = 0; e < 2; ++e) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < eyes_[e].size(); ++i) mean += direction(e, i);
    double a_c = 0, e_c = 0;
    if (mean.norm() > 1e-9) angles_from_direction(mean, a_c, e_c);
    p->centre_deg[e] = a_c;
    for (double v : cutoff[e]) worst[e] = std::max(worst[e], v);
    margin[e] = std::min(worst[e], 3 * typical);
    x_lo[e] = 1e300, x_hi[e] = -1e300;
    for (const auto& o : eyes_[e]) {
      const double x = wrap180(o.azimuth_deg - a_c) * std::cos(o.elevation_deg * kDegToRad);
      x_lo[e] = std::min(x_lo[e], x), x_hi[e] = std::max(x_hi[e], x);
      e_lo = std::min(e_lo, o.elevation_deg), e_hi = std::max(e_hi, o.elevation_deg);
    }
    x_lo[e] = std::max(-180.0, x_lo[e] - margin[e]), x_hi[e] = std::min(180.0, x_hi[e] + margin[e]);
  }
  const double m = std::max(margin[0], margin[1]);
  p->top_deg = std::min(90.0, e_hi + m);
  const double bottom = std::max(-90.0, e_lo - m);
  // Scale: s pixels per typical interommatidial angle, capped by the panel size.
  double span = std::max(p->top_deg - bottom, 1e-6);
  for (int e = 0; e < 2; ++e) span = std::max(span, x_hi[e] - x_lo[e]);
  p->px_per_deg = std::min(s / typical, kMaxPanelPx / span);
  p->height = std::max(1, static_cast<int>(std::ceil((p->top_deg - bottom) * p->px_per_deg)));
  for (int e = 0; e < 2; ++e) {
    p->left_deg[e] = x_lo[e];
    p->w[e] = std::max(1, static_cast<int>(std::ceil((x_hi[e] - x_lo[e]) * p->px_per_deg)));
  }
  p->x0[0] = 0;
  p->x0[1] = p->w[0] + 2 * s;
  p->width = p->x0[1] + p->w[1];

  // Owner of every pixel: the nearest ommatidium of that panel's eye, within the cut-off.
  p->owner.assign(static_cast<std::size_t>(p->width) * p->height, -1);
  for (int e = 0; e < 2; ++e) {
    if (eyes_[e].empty()) continue;
    const DirectionIndex index(unit_vectors_of(*this, e));
    const double search_deg = worst[e];
    const std::int32_t base = e == 0 ? 0 : static_cast<std::int32_t>(eyes_[0].size());
    for (int y = 0; y < p->height; ++y) {
      const double el = p->top_deg - (y + 0.5) / p->px_per_deg;
      const double ce = std::cos(el * kDegToRad);
      for (int x = 0; x < p->w[e]; ++x) {
        const double xd = p->left_deg[e] + (x + 0.5) / p->px_per_deg;
        if (!(std::fabs(xd) <= 180 * ce)) continue;  // outside the projection's outline
        const double az = p->centre_deg[e] + (ce > 0 ? xd / ce : 0.0);
        const Eigen::Vector3d q = direction_from_angles(az, el);
        const auto [j, angle_deg] = index.nearest({q.x(), q.y(), q.z()});
        if (j == DirectionIndex::npos || angle_deg > search_deg || angle_deg > cutoff[e][j]) continue;
        p->owner[static_cast<std::size_t>(y) * p->width + p->x0[e] + x] = base + static_cast<std::int32_t>(j);
      }
    }
  }
  cache_->panels.push_back(std::move(p));
  return *cache_->panels.back();
}

int CompoundEye::image_width(int s) const {
  if (layout_ == EyeLayout::Panels) return s < 1 ? 0 : panels(s).width;
  return 2 * ((x_max_ - x_min_ + 1) * s + s / 2) + 2 * s;
}
int CompoundEye::image_height(int s) const {
  if (layout_ == EyeLayout::Panels) return s < 1 ? 0 : panels(s).height;
  return (y_max_ - y_min_ + 1) * s;
}

void CompoundEye::pixel(int eye, std::size_t index, int s, int& x0, int& y0) const {
  const EyeOmmatidium& o = eyes_[eye][index];
  if (layout_ == EyeLayout::Panels) {
    if (s < 1) throw InputError("", 0, "ommatidium_px", "must be at least 1 pixel");
    const Panels& p = panels(s);
    const double xd = wrap180(o.azimuth_deg - p.centre_deg[eye]) * std::cos(o.elevation_deg * kDegToRad);
    const int x = static_cast<int>(std::floor((xd - p.left_deg[eye]) * p.px_per_deg));
    const int y = static_cast<int>(std::floor((p.top_deg - o.elevation_deg) * p.px_per_deg));
    x0 = p.x0[eye] + std::clamp(x, 0, p.w[eye] - 1);
    y0 = std::clamp(y, 0, p.height - 1);
    return;
  }
  const bool odd = (o.row % 2) != 0;
  y0 = (y_max_ - o.row) * s;
  if (eye == 1) {
    // Right eye: lateral (larger column) to the right; odd rows shift right.
    x0 = image_width(s) / 2 + s + (o.column - x_min_) * s + (odd ? s / 2 : 0);
  } else {
    // Left eye: mirrored, lateral to the left; odd rows shift left, i.e. even rows right.
    x0 = (o.column + x_max_) * s + (odd ? 0 : s / 2);
  }
}

Image CompoundEye::paint(const std::vector<Rgb>& colours, int s) const {
  if (s < 1) throw InputError("", 0, "ommatidium_px", "must be at least 1 pixel");
  if (colours.size() != size()) throw InputError("", 0, "colours", "one colour per ommatidium expected");
  if (layout_ == EyeLayout::Panels) {
    const Panels& p = panels(s);
    Image img(p.width, p.height);
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const std::int32_t k = p.owner[static_cast<std::size_t>(y) * p.width + x];
        if (k < 0) continue;
        img.at(x, y, 0) = colours[k].r;
        img.at(x, y, 1) = colours[k].g;
        img.at(x, y, 2) = colours[k].b;
      }
    return img;
  }
  Image img(image_width(s), image_height(s));
  std::size_t k = 0;
  for (int eye = 0; eye < 2; ++eye)
    for (std::size_t i = 0; i < eyes_[eye].size(); ++i, ++k) {
      int x0, y0;
      pixel(eye, i, s, x0, y0);
      for (int y = y0; y < y0 + s; ++y)
        for (int x = x0; x < x0 + s; ++x) {
          img.at(x, y, 0) = colours[k].r;
          img.at(x, y, 1) = colours[k].g;
          img.at(x, y, 2) = colours[k].b;
        }
    }
  return img;
}

CompoundEye load_eye_file_eye(const std::string& path, double scale_m_per_mm) {
  return CompoundEye::from_eye_file(eye::load_eye_file(path), scale_m_per_mm, path);
}

LocalAcceptance apply_local_acceptance(CompoundEye& eye, double reference_acceptance_deg) {
  check_acceptance(reference_acceptance_deg, "reference acceptance");
  const std::vector<double>& right = eye.interommatidial_angles_deg(1);
  const std::vector<double>& left = eye.interommatidial_angles_deg(0);
  // The right-eye ommatidium nearest the frontal equator (azimuth 0, elevation 0).
  const Eigen::Vector3d front(0, 0, -1);
  LocalAcceptance out{};
  double best = 1e300;
  for (std::size_t i = 0; i < eye.ommatidia(1).size(); ++i) {
    const double a = angle_between_rad(eye.direction(1, i), front);
    if (a < best) best = a, out.reference_index = i;
  }
  out.reference_spacing_deg = right[out.reference_index];
  if (!(out.reference_spacing_deg > 0))
    throw InputError("", 0, "acceptance_rule",
                     "the frontal ommatidium's neighbours share its direction: interommatidial angle 0");
  out.k = reference_acceptance_deg / out.reference_spacing_deg;
  out.min_acceptance_deg = 1e300, out.max_acceptance_deg = -1e300;
  for (int e = 0; e < 2; ++e) {
    const std::vector<double>& s = e == 0 ? left : right;
    for (std::size_t i = 0; i < s.size(); ++i) {
      // Exactly the reference value where the spacing equals the reference's.
      const double acc = s[i] == out.reference_spacing_deg ? reference_acceptance_deg : out.k * s[i];
      if (!(acc > 0) || !(acc < 180))
        throw InputError("", 0, "acceptance_rule",
                         std::string(e == 0 ? "left" : "right") + " eye, ommatidium " + std::to_string(i) +
                             ": derived acceptance angle " + std::to_string(acc) + " deg is outside (0, 180)");
      eye.set_acceptance_deg(e, i, acc);
      out.min_acceptance_deg = std::min(out.min_acceptance_deg, acc);
      out.max_acceptance_deg = std::max(out.max_acceptance_deg, acc);
    }
  }
  return out;
}

double agent_azimuth_deg(double azimuth_deg) {
  const double a = wrap180(azimuth_deg);
  return a == 0 ? 0.0 : a;  // -0 (the mirrored 0 of the left eye) prints as "-0"
}

std::vector<double> agent_directions(const CompoundEye& eye, const Pose& pose) {
  std::vector<double> out;
  out.reserve(3 * eye.size());
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i) {
      const Eigen::Vector3d d = (pose.rotation() * eye.direction(e, i)).normalized();
      out.insert(out.end(), {d.x(), d.y(), d.z()});
    }
  return out;
}

namespace {
void check_agent_columns(const CompoundEye& eye, const std::vector<Rgb>& colours, const AgentColumns& extra) {
  if (colours.size() != eye.size()) throw InputError("", 0, "colours", "one colour per ommatidium expected");
  if (!extra.names.empty() && extra.rows.size() != eye.size())
    throw InputError("", 0, "agent columns", "one row per ommatidium expected");
  for (const auto& r : extra.rows)
    if (r.size() != extra.names.size()) throw InputError("", 0, "agent columns", "one value per column expected");
}
}  // namespace

std::string agent_csv(const CompoundEye& eye, const std::vector<Rgb>& colours, const Pose& pose,
                      const AgentColumns& extra) {
  check_agent_columns(eye, colours, extra);
  const std::vector<double> dir = agent_directions(eye, pose);
  std::string out = "eye,index,azimuth_deg,elevation_deg,r,g,b,dir_x,dir_y,dir_z";
  for (const auto& n : extra.names) out += "," + n;
  out += "\n";
  char buf[320];
  std::size_t k = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k) {
      const auto& o = eye.ommatidia(e)[i];
      std::snprintf(buf, sizeof buf, "%d,%zu,%.17g,%.17g,%.9g,%.9g,%.9g,%.17g,%.17g,%.17g", e, i,
                    agent_azimuth_deg(o.azimuth_deg), o.elevation_deg, colours[k].r, colours[k].g, colours[k].b,
                    dir[3 * k], dir[3 * k + 1], dir[3 * k + 2]);
      out += buf;
      if (!extra.names.empty())
        for (double v : extra.rows[k]) {
          std::snprintf(buf, sizeof buf, ",%.9g", v);
          out += buf;
        }
      out += "\n";
    }
  return out;
}

std::string agent_npy(const CompoundEye& eye, const std::vector<Rgb>& colours, const Pose& pose,
                      const AgentColumns& extra) {
  check_agent_columns(eye, colours, extra);
  const std::vector<double> dir = agent_directions(eye, pose);
  const std::size_t cols = 10 + extra.names.size();
  // NPY format 1.0: magic, version, little-endian header length, a Python
  // dict literal padded with spaces to a multiple of 64 bytes, then the data.
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(eye.size()) + ", " +
                       std::to_string(cols) + "), }";
  const std::size_t prefix = 10;
  std::size_t total = prefix + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const std::uint16_t len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xFF);
  out += static_cast<char>(len >> 8);
  out += header;
  std::size_t k = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k) {
      const auto& o = eye.ommatidia(e)[i];
      const double row[10] = {static_cast<double>(e), static_cast<double>(i), agent_azimuth_deg(o.azimuth_deg),
                              o.elevation_deg, colours[k].r, colours[k].g, colours[k].b,
                              dir[3 * k], dir[3 * k + 1], dir[3 * k + 2]};
      out.append(reinterpret_cast<const char*>(row), sizeof row);  // x86-64: little-endian
      if (!extra.names.empty())
        out.append(reinterpret_cast<const char*>(extra.rows[k].data()), extra.rows[k].size() * sizeof(double));
    }
  return out;
}

}  // namespace beeview::render
