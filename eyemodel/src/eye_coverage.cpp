// Eye metrics: coverage cones, the field of view of one and both eyes (eye_metrics.h).
#include "beeview/eyemodel/eye_metrics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "metrics_common.h"

namespace beeview::eye {
using namespace detail;

// ---------------------------------------------------------------------------
// Coverage cones

std::vector<CoverageCone> coverage_cones(const std::vector<Direction>& eye, const CoverageOptions& o) {
  for (const auto& d : eye) check_direction(d);
  const bool fixed = o.fixed_half_angle_deg != 0;
  if (fixed && (!std::isfinite(o.fixed_half_angle_deg) || !(o.fixed_half_angle_deg > 0) ||
                !(o.fixed_half_angle_deg <= 90)))
    throw std::invalid_argument("coverage_cones: fixed half-angle must be in (0, 90] degrees");
  std::vector<CoverageCone> out;
  out.reserve(eye.size());
  if (fixed) {
    for (const auto& d : eye) out.push_back({d, o.fixed_half_angle_deg});
    return out;
  }
  if (o.neighbours < 1) throw std::invalid_argument("coverage_cones: neighbours must be >= 1");
  if (!std::isfinite(o.spacing_factor) || !(o.spacing_factor > 0))
    throw std::invalid_argument("coverage_cones: spacing factor must be positive");
  if (eye.size() < static_cast<std::size_t>(o.neighbours) + 1)
    throw std::invalid_argument("coverage_cones: the eye needs at least neighbours + 1 ommatidia");
  const DirectionIndex index = direction_index(eye);
  const std::size_t k = static_cast<std::size_t>(o.neighbours);
  for (std::size_t i = 0; i < eye.size(); ++i) {
    // Coincident directions (< 1e-9 degrees) count as one ommatidium.
    auto nn = index.k_nearest(index.vector(i), k + 8, i);
    std::vector<double> d;
    for (const auto& [j, t] : nn)
      if (t >= 1e-9 && d.size() < k) d.push_back(t);
    if (d.size() < k) {
      nn = index.k_nearest(index.vector(i), eye.size(), i);
      d.clear();
      for (const auto& [j, t] : nn)
        if (t >= 1e-9 && d.size() < k) d.push_back(t);
    }
    if (d.empty()) throw std::invalid_argument("coverage_cones: all directions coincide");
    const std::size_t m = d.size();
    const double median = m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]);
    out.push_back({eye[i], std::min(90.0, o.spacing_factor * median)});
  }
  return out;
}

std::vector<CoverageCone> mirror_cones(const std::vector<CoverageCone>& cones) {
  std::vector<CoverageCone> out;
  out.reserve(cones.size());
  for (const auto& c : cones) {
    check_direction(c.axis);
    out.push_back({{-c.axis.azimuth_deg, c.axis.elevation_deg}, c.half_angle_deg});
  }
  return out;
}

// ---------------------------------------------------------------------------
// Coverage

Coverage::Coverage(const std::vector<CoverageCone>& cones, double latitude_step_deg) {
  if (!std::isfinite(latitude_step_deg) || !(latitude_step_deg > 0) || !(latitude_step_deg <= 1) ||
      !is_multiple(180.0, latitude_step_deg))
    throw std::invalid_argument("Coverage: latitude step must be in (0, 1] and divide 180");
  bands_ = static_cast<int>(std::lround(180.0 / latitude_step_deg));
  step_deg_ = 180.0 / bands_;
  lower_.assign(bands_, {});
  mid_.assign(bands_, {});
  upper_.assign(bands_, {});
  edge_.assign(bands_ + 1, {});
  // Cones per band, in order of azimuth (wrapped to [0, 360)), so that the
  // arcs of a band arrive almost sorted.
  std::vector<std::size_t> by_azimuth(cones.size());
  for (std::size_t i = 0; i < cones.size(); ++i) {
    by_azimuth[i] = i;
    check_direction(cones[i].axis);
  }
  std::sort(by_azimuth.begin(), by_azimuth.end(), [&](std::size_t a, std::size_t b) {
    return wrap_deg(cones[a].axis.azimuth_deg, 0.0) < wrap_deg(cones[b].axis.azimuth_deg, 0.0);
  });
  std::vector<std::vector<std::size_t>> in_band(bands_);
  for (std::size_t i : by_azimuth) {
    const auto& c = cones[i];
    check_direction(c.axis);
    if (!std::isfinite(c.half_angle_deg) || !(c.half_angle_deg > 0) || !(c.half_angle_deg <= 90))
      throw std::invalid_argument("Coverage: cone half-angles must be in (0, 90] degrees");
    if (c.axis.elevation_deg < -90 || c.axis.elevation_deg > 90)
      throw std::invalid_argument("Coverage: cone elevations must be in [-90, 90]");
    const double lo = std::max(-90.0, c.axis.elevation_deg - c.half_angle_deg);
    const double hi = std::min(90.0, c.axis.elevation_deg + c.half_angle_deg);
    const int b0 = std::clamp(static_cast<int>(std::floor((lo + 90.0) / step_deg_ - 1e-9)), 0, bands_ - 1);
    const int b1 = std::clamp(static_cast<int>(std::floor((hi + 90.0) / step_deg_ + 1e-9)), 0, bands_ - 1);
    for (int b = b0; b <= b1; ++b) in_band[b].push_back(i);
  }
  // Per cone: the trigonometry the half-widths need.
  struct ConeTrig {
    double ac, ec, r, sin_c, cos_c, cos_r, e_star;  // e_star: widest latitude, NaN if none
  };
  std::vector<ConeTrig> trig(cones.size());
  for (std::size_t i = 0; i < cones.size(); ++i) {
    const auto& c = cones[i];
    ConeTrig t{c.axis.azimuth_deg, c.axis.elevation_deg, c.half_angle_deg, std::sin(c.axis.elevation_deg * kDegToRad),
               std::cos(c.axis.elevation_deg * kDegToRad), std::cos(c.half_angle_deg * kDegToRad),
               std::numeric_limits<double>::quiet_NaN()};
    if (t.cos_r > 1e-12) {
      const double sv = t.sin_c / t.cos_r;  // widest latitude: sin e* = sin ec / cos r
      if (std::fabs(sv) <= 1.0) t.e_star = std::asin(sv) / kDegToRad;
    }
    trig[i] = t;
  }
  // Half-width on latitude e (sin_e, cos_e given): as cap_half_width_deg.
  auto half = [](const ConeTrig& t, double e, double sin_e, double cos_e) {
    if (cos_e < 1e-12 || t.cos_c < 1e-12) return cap_half_width_deg(e, t.ec, t.r);
    const double q = (t.cos_r - sin_e * t.sin_c) / (cos_e * t.cos_c);
    if (q <= -1.0) return 180.0;
    if (q >= 1.0) return -1.0;
    return std::acos(q) / kDegToRad;
  };
  auto latitude = [&](int k) { return k == bands_ ? 90.0 : -90.0 + k * step_deg_; };
  const std::vector<std::size_t> none;
  // Bands (and their lower edges) are independent: split them over threads.
  auto work = [&](int b_begin, int b_end) {
    for (int b = b_begin; b < b_end; ++b) {
      const double e1 = latitude(b), e2 = latitude(b + 1), em = 0.5 * (e1 + e2);
      const double s1 = std::sin(e1 * kDegToRad), c1 = std::cos(e1 * kDegToRad), s2 = std::sin(e2 * kDegToRad),
                   c2 = std::cos(e2 * kDegToRad), sm = std::sin(em * kDegToRad), cm = std::cos(em * kDegToRad);
      Arcs lo, mid, up, edge;
      for (std::size_t i : in_band[b]) {
        const ConeTrig& t = trig[i];
        const double w1 = half(t, e1, s1, c1), w2 = half(t, e2, s2, c2), wm = half(t, em, sm, cm);
        double wmax = std::max(std::max(w1, w2), wm);
        if (t.e_star > e1 && t.e_star < e2) wmax = std::max(wmax, cap_half_width_deg(t.e_star, t.ec, t.r));
        const double wmin = (w1 < 0 || w2 < 0) ? -1.0 : std::min(std::min(w1, w2), wm);
        add_arc(lo, t.ac, wmin);
        add_arc(mid, t.ac, wm);
        add_arc(up, t.ac, wmax);
        add_arc(edge, t.ac, w1);
      }
      // The lower edge also meets the cones of the band below.
      for (std::size_t i : (b > 0 ? in_band[b - 1] : none)) add_arc(edge, trig[i].ac, half(trig[i], e1, s1, c1));
      lower_[b] = merge_nearly_sorted_arcs(std::move(lo));
      mid_[b] = merge_nearly_sorted_arcs(std::move(mid));
      upper_[b] = merge_nearly_sorted_arcs(std::move(up));
      edge_[b] = merge_arcs(std::move(edge));  // two sorted runs
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = cones.size() < 500 ? 1 : static_cast<int>(std::min(4u, hw));
  if (threads <= 1) {
    work(0, bands_);
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, bands_ * t / threads, bands_ * (t + 1) / threads);
    work(0, bands_ / threads);
    for (auto& th : pool) th.join();
  }
  {  // the top edge, e = 90
    Arcs edge;
    for (std::size_t i : in_band[bands_ - 1]) add_arc(edge, trig[i].ac, cap_half_width_deg(90.0, trig[i].ec, trig[i].r));
    edge_[bands_] = merge_arcs(std::move(edge));
  }
}

Coverage Coverage::united(const Coverage& o) const {
  if (o.bands_ != bands_) throw std::invalid_argument("Coverage: different latitude steps");
  Coverage r = *this;
  for (int b = 0; b < bands_; ++b) {
    r.lower_[b] = unite_arcs(lower_[b], o.lower_[b]);
    r.mid_[b] = unite_arcs(mid_[b], o.mid_[b]);
    r.upper_[b] = unite_arcs(upper_[b], o.upper_[b]);
  }
  for (int k = 0; k <= bands_; ++k) r.edge_[k] = unite_arcs(edge_[k], o.edge_[k]);
  return r;
}

Coverage Coverage::intersected(const Coverage& o) const {
  if (o.bands_ != bands_) throw std::invalid_argument("Coverage: different latitude steps");
  Coverage r = *this;
  for (int b = 0; b < bands_; ++b) {
    r.lower_[b] = intersect_arcs(lower_[b], o.lower_[b]);
    r.mid_[b] = intersect_arcs(mid_[b], o.mid_[b]);
    r.upper_[b] = intersect_arcs(upper_[b], o.upper_[b]);
  }
  for (int k = 0; k <= bands_; ++k) r.edge_[k] = intersect_arcs(edge_[k], o.edge_[k]);
  return r;
}

Coverage Coverage::complement() const {
  Coverage r = *this;
  for (int b = 0; b < bands_; ++b) {
    r.lower_[b] = complement_arcs(upper_[b]);
    r.mid_[b] = complement_arcs(mid_[b]);
    r.upper_[b] = complement_arcs(lower_[b]);
  }
  for (int k = 0; k <= bands_; ++k) r.edge_[k] = complement_arcs(edge_[k]);
  return r;
}

int Coverage::edge_index(double e) const {
  if (bands_ == 0) throw std::invalid_argument("Coverage: empty (default-constructed)");
  if (!std::isfinite(e) || e < -90.0 - 1e-9 || e > 90.0 + 1e-9)
    throw std::invalid_argument("Coverage: latitude must be in [-90, 90]");
  const double q = (e + 90.0) / step_deg_;
  const double k = std::round(q);
  if (std::fabs(q - k) > 1e-9 * std::max(1.0, q))
    throw std::invalid_argument("Coverage: latitude " + std::to_string(e) + " is not on the latitude grid");
  return static_cast<int>(k);
}

SolidAngleSr Coverage::solid_angle_sr(double e1, double e2) const {
  const int k1 = edge_index(e1), k2 = edge_index(e2);
  if (!(k2 > k1)) throw std::invalid_argument("Coverage: need e1 < e2");
  SolidAngleSr s;
  for (int b = k1; b < k2; ++b) {
    const double lo = -90.0 + b * step_deg_, hi = (b + 1 == bands_) ? 90.0 : lo + step_deg_;
    const double w = kDegToRad * (std::sin(hi * kDegToRad) - std::sin(lo * kDegToRad));
    s.lower += arcs_length(lower_[b]) * w;
    s.value += arcs_length(mid_[b]) * w;
    s.upper += arcs_length(upper_[b]) * w;
  }
  s.lower = std::min(s.lower, s.value);
  s.upper = std::max(s.upper, s.value);
  return s;
}

SolidAngleSr Coverage::solid_angle_sr() const { return solid_angle_sr(-90.0, 90.0); }

double Coverage::width_deg(double e) const { return arcs_length(edge_[edge_index(e)]); }

double Coverage::width_deg(double e, double from, double to) const {
  return arcs_length(intersect_arcs(edge_[edge_index(e)], range_arcs(from, to)));
}

// ---------------------------------------------------------------------------
// Both eyes

BinocularField binocular_field(const std::vector<CoverageCone>& right, const std::vector<CoverageCone>& left,
                               double band_deg, double profile_step_deg, double latitude_step_deg) {
  return binocular_field(Coverage(right, latitude_step_deg), Coverage(left, latitude_step_deg), band_deg,
                         profile_step_deg);
}

BinocularField binocular_field(const Coverage& R, const Coverage& L, double band_deg, double profile_step_deg) {
  if (R.latitude_step_deg() != L.latitude_step_deg() || !(R.latitude_step_deg() > 0))
    throw std::invalid_argument("binocular_field: the coverages need the same latitude grid");
  const double step = R.latitude_step_deg();
  for (double x : {band_deg, profile_step_deg})
    if (!std::isfinite(x) || !(x > 0) || !is_multiple(x, step) || !is_multiple(180.0, x))
      throw std::invalid_argument("binocular_field: band and profile steps must be multiples of the latitude step "
                                  "dividing 180");
  const Coverage U = R.united(L), O = R.intersected(L), B = U.complement();
  BinocularField f;
  f.right_sr = R.solid_angle_sr();
  f.left_sr = L.solid_angle_sr();
  f.union_sr = U.solid_angle_sr();
  f.overlap_sr = O.solid_angle_sr();
  f.blind_sr = B.solid_angle_sr();
  auto widths = [&](double e) {
    LatitudeWidths w;
    w.elevation_deg = e;
    w.right_deg = R.width_deg(e);
    w.left_deg = L.width_deg(e);
    w.union_deg = U.width_deg(e);
    w.overlap_frontal_deg = O.width_deg(e, -90, 90);
    w.overlap_caudal_deg = O.width_deg(e, 90, 270);
    w.blind_frontal_deg = B.width_deg(e, -90, 90);
    w.blind_caudal_deg = B.width_deg(e, 90, 270);
    return w;
  };
  f.equator = widths(0.0);
  const int np = static_cast<int>(std::lround(180.0 / profile_step_deg));
  for (int k = 0; k <= np; ++k) f.profile.push_back(widths(std::clamp(-90.0 + k * profile_step_deg, -90.0, 90.0)));
  const int nb = static_cast<int>(std::lround(180.0 / band_deg));
  for (int k = 0; k < nb; ++k) {
    const double e1 = -90.0 + k * band_deg, e2 = (k + 1 == nb) ? 90.0 : e1 + band_deg;
    f.bands.push_back({e1, e2, R.solid_angle_sr(e1, e2).value, U.solid_angle_sr(e1, e2).value,
                       O.solid_angle_sr(e1, e2).value, B.solid_angle_sr(e1, e2).value});
  }
  return f;
}

}  // namespace beeview::eye
