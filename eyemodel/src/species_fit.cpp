#include "beeview/eyemodel/species_fit.h"

#include <ceres/ceres.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "beeview/core/angles.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"

namespace beeview::eye {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Bounds of the fitted constants (degrees).
constexpr double kLowerBoundDeg = 0.2;
constexpr double kUpperBoundDeg = 30.0;
// Neighbours per ommatidium (the hexagonal lattice's first shell) and the
// search radius for them (degrees; beyond any bee's spacing).
constexpr std::size_t kNeighbours = 6;
// Width of the soft selection at the sixth neighbour (relative to its
// distance), and how far beyond it weights are summed (in widths).
constexpr double kSoftWidth = 0.05;
constexpr double kSoftCutoff = 12.0;
constexpr double kSearchRadiusDeg = 8.0;
constexpr double kMaxAbsElevationDeg = 75.0;
constexpr double kBalanceLimit = 0.2;
// Fit, then this many - 1 rounds of simulation-based bias correction.
constexpr int kCorrectionRounds = 5;  // the fit and four corrections
// Cap of the simulated eyes of the correction rounds (a bee eye has < 10^4).
constexpr std::size_t kMaxSimulatedOmmatidia = 100000;

struct Vec3 {
  double x, y, z;
};
Vec3 unit(double a_deg, double e_deg) {
  const double a = a_deg * kDegToRad, e = e_deg * kDegToRad;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}
double dot(const Vec3& p, const Vec3& q) { return p.x * q.x + p.y * q.y + p.z * q.z; }

// Zone of a point by the quadrant rule of zone_routine.h.
int zone_of(double a, double e) {
  if (a >= 0) return e >= 0 ? 1 : 2;
  return e <= 0 ? 3 : 4;
}

double row_distance_deg(const InterommatidialAngles& g, double e) {
  return 0.5 * (g.v_min_deg + (g.v_max_deg - g.v_min_deg) * std::fabs(e) / 90.0);
}

// Soft six-neighbour moments of offsets sorted by distance: weights
// w = 1 / (1 + exp((r - rho) / tau)) with rho halfway between the 6th and 7th
// distance and tau = kSoftWidth rho, so the moments change continuously when
// two neighbours swap places (where a lattice's first shell changes).
struct Offset {
  double r, x, y;
};
// balance: |sum w offset| / sum w r (0 for a symmetric neighbourhood).
bool soft_moments(std::vector<Offset>& near, double& xx, double& yy, double* balance = nullptr) {
  if (near.size() < kNeighbours + 1) return false;
  std::sort(near.begin(), near.end(), [](const Offset& p, const Offset& q) { return p.r < q.r; });
  const double rho = 0.5 * (near[kNeighbours - 1].r + near[kNeighbours].r);
  if (!(rho > 0)) return false;
  const double tau = kSoftWidth * rho;
  double w_sum = 0, sxx = 0, syy = 0, sx = 0, sy = 0, sr = 0;
  for (const Offset& o : near) {
    if (o.r > rho + kSoftCutoff * tau) break;
    const double w = 1.0 / (1.0 + std::exp((o.r - rho) / tau));
    w_sum += w;
    sxx += w * o.x * o.x;
    syy += w * o.y * o.y;
    sx += w * o.x;
    sy += w * o.y;
    sr += w * o.r;
  }
  xx = sxx / w_sum;
  yy = syy / w_sum;
  if (balance) *balance = std::sqrt(sx * sx + sy * sy) / sr;
  return true;
}

// The lattice with unit in-row spacing and row distance q (rows along x,
// every other row shifted by 1/2): its soft moments, tabulated over log q.
struct LatticeTable {
  static constexpr int kSize = 4001;
  static constexpr double kLogMin = -6.2, kLogMax = 4.7;  // q in [0.002, 110]
  std::array<double, kSize> xx{}, yy{};
  LatticeTable() {
    for (int i = 0; i < kSize; ++i) {
      const double q = std::exp(kLogMin + (kLogMax - kLogMin) * i / (kSize - 1));
      // All points within a radius that holds the first shells in both the
      // dense direction (spacing min(1, 2q)) and by area (1 point per q).
      const double radius = 1.6 * std::max(4.0 * std::min(1.0, 2.0 * q), std::sqrt(40.0 * q / kPi));
      std::vector<Offset> pts;
      const int nmax = static_cast<int>(std::ceil(radius / q)) + 1;
      const int mmax = static_cast<int>(std::ceil(radius)) + 1;
      for (int n = -nmax; n <= nmax; ++n)
        for (int m = -mmax; m <= mmax; ++m) {
          if (m == 0 && n == 0) continue;
          const double x = m + ((n % 2) != 0 ? 0.5 : 0.0), y = n * q;
          const double r = std::hypot(x, y);
          if (r <= radius) pts.push_back({r, x, y});
        }
      soft_moments(pts, xx[i], yy[i]);
    }
  }
  static const LatticeTable& get() {
    static const LatticeTable table;
    return table;
  }
};

struct Target {
  double a, e;
  LatticeMoments m;
  // Simulated minus predicted moments, in units of the predicted xx + yy.
  std::array<double, 2> correction{0.0, 0.0};
};

// Residuals of one ommatidium: the differences of the two moments, relative
// to the predicted xx + yy (one of the two may be ~0 for extreme lattices).
struct MomentResidual {
  MomentResidual(const Target* t, const ZoneRoutineOptions* opt) : t_(t), opt_(opt) {}
  bool operator()(const double* const g, double* r) const {
    InterommatidialAngles a{g[0], g[1], g[2], g[3], g[4]};
    const auto h = horizontal_angle_deg(zone_of(t_->a, t_->e), t_->a, t_->e, a, *opt_);
    if (!h || !(*h > 0)) return false;
    const LatticeMoments p = predicted_lattice_moments(*h, row_distance_deg(a, t_->e));
    const double scale = p.xx + p.yy;
    if (!(scale > 0)) return false;
    r[0] = (t_->m.xx - p.xx) / scale - t_->correction[0];
    r[1] = (t_->m.yy - p.yy) / scale - t_->correction[1];
    return std::isfinite(r[0]) && std::isfinite(r[1]);
  }
  const Target* t_;
  const ZoneRoutineOptions* opt_;
};

void check_directions(const std::vector<Direction>& eye, const std::string& label) {
  for (std::size_t i = 0; i < eye.size(); ++i) {
    const Direction& d = eye[i];
    if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg) || d.elevation_deg < -90 ||
        d.elevation_deg > 90 || d.azimuth_deg < -90 || d.azimuth_deg >= 270)
      throw InputError(label, 0, "ommatidium " + std::to_string(i + 1),
                       "direction must be finite with azimuth in [-90, 270) and elevation in [-90, 90] degrees "
                       "(the right eye in the model frame)");
  }
}

}  // namespace

std::vector<LatticeMoments> lattice_moments(const std::vector<Direction>& eye) {
  const std::size_t n = eye.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t p, std::size_t q) { return eye[p].elevation_deg < eye[q].elevation_deg; });
  std::vector<Vec3> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = unit(eye[i].azimuth_deg, eye[i].elevation_deg);
  std::vector<LatticeMoments> out(n);
  for (std::size_t oi = 0; oi < n; ++oi) {
    const std::size_t i = order[oi];
    const double a = eye[i].azimuth_deg * kDegToRad, e = eye[i].elevation_deg * kDegToRad;
    const Vec3 east{std::cos(a), 0.0, std::sin(a)};
    const Vec3 north{-std::sin(e) * std::sin(a), std::cos(e), std::sin(e) * std::cos(a)};
    std::vector<Offset> near;
    auto visit = [&](std::size_t j) {
      const double c = dot(v[i], v[j]);
      const double px = dot(v[j], east), py = dot(v[j], north);
      const double s = std::sqrt(px * px + py * py);
      if (!(s > 0)) return;
      const double r = std::atan2(s, c) / kDegToRad;  // great-circle angle, degrees
      if (r > kSearchRadiusDeg) return;
      near.push_back({r, r * px / s, r * py / s});
    };
    for (std::size_t oj = oi + 1; oj < n && eye[order[oj]].elevation_deg - eye[i].elevation_deg <= kSearchRadiusDeg;
         ++oj)
      visit(order[oj]);
    for (std::size_t oj = oi; oj-- > 0 && eye[i].elevation_deg - eye[order[oj]].elevation_deg <= kSearchRadiusDeg;)
      visit(order[oj]);
    LatticeMoments& m = out[i];
    double balance = 1;
    if (!soft_moments(near, m.xx, m.yy, &balance)) continue;
    m.interior = balance < kBalanceLimit && std::fabs(eye[i].elevation_deg) <= kMaxAbsElevationDeg;
  }
  return out;
}

LatticeMoments predicted_lattice_moments(double h_deg, double row_deg) {
  LatticeMoments p;
  if (!(h_deg > 0) || !(row_deg > 0) || !std::isfinite(h_deg) || !std::isfinite(row_deg)) return p;
  const LatticeTable& t = LatticeTable::get();
  const double u = (std::log(row_deg / h_deg) - LatticeTable::kLogMin) / (LatticeTable::kLogMax - LatticeTable::kLogMin) *
                   (LatticeTable::kSize - 1);
  if (!(u >= 0 && u <= LatticeTable::kSize - 1)) return p;  // outside the table: no prediction
  const int i = std::min(static_cast<int>(u), LatticeTable::kSize - 2);
  const double f = u - i;
  p.xx = h_deg * h_deg * ((1 - f) * t.xx[i] + f * t.xx[i + 1]);
  p.yy = h_deg * h_deg * ((1 - f) * t.yy[i] + f * t.yy[i + 1]);
  p.interior = true;
  return p;
}

BorderTables outline_border(const std::vector<Direction>& eye, double band_deg, const std::string& label) {
  if (!(band_deg >= 1 && band_deg <= 30)) throw InputError(label, 0, "border_band_deg", "must be in [1, 30] degrees");
  check_directions(eye, label);
  if (eye.empty()) throw InputError(label, 0, "ommatidia", "the eye has no ommatidia");
  double e_lo = 90, e_hi = -90;
  for (const Direction& d : eye) e_lo = std::min(e_lo, d.elevation_deg), e_hi = std::max(e_hi, d.elevation_deg);
  const int bands = std::max(1, static_cast<int>(std::ceil((e_hi - e_lo) / band_deg)));
  std::vector<double> lat(bands, -1e9), fro(bands, 1e9);
  std::vector<int> count(bands, 0);
  for (const Direction& d : eye) {
    const int b = std::clamp(static_cast<int>((d.elevation_deg - e_lo) / band_deg), 0, bands - 1);
    lat[b] = std::max(lat[b], d.azimuth_deg);
    fro[b] = std::min(fro[b], d.azimuth_deg);
    ++count[b];
  }
  std::vector<BorderPoint> lp, fp;
  for (int b = 0; b < bands; ++b) {
    if (count[b] == 0) continue;
    const double e = e_lo + (b + 0.5) * band_deg;
    // Both sides measure from the midline: the lateral border is >= 0 too.
    lp.push_back({std::clamp(e, -90.0, 90.0), std::max(lat[b], 0.0)});
    // The zone model's rows all start at the midline: the frontal border is <= 0.
    fp.push_back({std::clamp(e, -90.0, 90.0), std::min(fro[b], 0.0)});
  }
  // Caps: the outline closes half a band beyond the outermost bands.
  const double cap_lo = std::max(-90.0, e_lo), cap_hi = std::min(90.0, e_lo + bands * band_deg);
  const double close_lo = 0.5 * (lp.front().azimuth_deg + fp.front().azimuth_deg);
  const double close_hi = 0.5 * (lp.back().azimuth_deg + fp.back().azimuth_deg);
  if (cap_lo < lp.front().elevation_deg) {
    lp.insert(lp.begin(), {cap_lo, std::max(close_lo, 0.0)});
    fp.insert(fp.begin(), {cap_lo, std::min(close_lo, 0.0)});
  }
  if (cap_hi > lp.back().elevation_deg) {
    lp.push_back({cap_hi, std::max(close_hi, 0.0)});
    fp.push_back({cap_hi, std::min(close_hi, 0.0)});
  }
  return {make_border_table(lp, label, "border.lateral"), make_border_table(fp, label, "border.frontal")};
}

SpeciesFit fit_species(const std::vector<Direction>& eye, double acceptance_deg, const std::string& name,
                       const std::string& source, const SpeciesFitOptions& o, const std::string& label) {
  if (!(o.loss_scale > 0) || !std::isfinite(o.loss_scale)) throw InputError(label, 0, "loss_scale", "must be > 0");
  if (o.max_iterations < 1) throw InputError(label, 0, "max_iterations", "must be >= 1");
  for (double v : {o.start.h_min_deg, o.start.h_mid_deg, o.start.h_max_deg, o.start.v_min_deg, o.start.v_max_deg})
    if (!(v >= kLowerBoundDeg && v <= kUpperBoundDeg))
      throw InputError(label, 0, "start", "starting constants must lie in [0.2, 30] degrees");
  if (!(acceptance_deg > 0 && acceptance_deg < 180))
    throw InputError(label, 0, "acceptance", "must be in (0, 180) degrees");
  check_directions(eye, label);
  if (eye.size() < 50)
    throw InputError(label, 0, "ommatidia",
                     "fitting needs at least 50 ommatidia in the eye, got " + std::to_string(eye.size()));

  const std::vector<LatticeMoments> moments = lattice_moments(eye);
  std::vector<Target> targets;
  for (std::size_t i = 0; i < eye.size(); ++i)
    if (moments[i].interior) targets.push_back({eye[i].azimuth_deg, eye[i].elevation_deg, moments[i]});
  if (targets.size() < 20)
    throw InputError(label, 0, "ommatidia",
                     "only " + std::to_string(targets.size()) +
                         " ommatidia have a balanced neighbourhood; at least 20 are needed");

  const ZoneRoutineOptions opt = clean_profile();
  const InterommatidialAngles& s = o.start;
  std::array<double, 5> g = {s.h_min_deg, s.h_mid_deg, s.h_max_deg, s.v_min_deg, s.v_max_deg};
  ceres::Solver::Summary summary;
  std::array<double, 5> std_error = {kInf, kInf, kInf, kInf, kInf};
  double initial_cost = -1;
  int iterations = 0;
  bool converged = true;
  const BorderTables outline = outline_border(eye, o.border_band_deg, label);
  for (int round = 0; round < kCorrectionRounds; ++round) {
    if (round > 0) {
      // Bias correction by simulation: the zone model's own eye at the
      // current constants, its sums against the analytic prediction, carried
      // to each target ommatidium from the nearest simulated one.
      Species sim;
      sim.angles = {g[0], g[1], g[2], g[3], g[4]};
      sim.lateral = outline.lateral;
      sim.frontal = outline.frontal;
      sim.pole_guard_deg = 89.0;
      sim.lateral_outside_deg = 0;
      sim.frontal_outside_deg = 0;
      ZoneRoutineOptions sim_opt = opt;
      sim_opt.max_ommatidia = kMaxSimulatedOmmatidia;
      Eye sim_eye;
      try {
        sim_eye = generate_eye(sim, BorderMethod::Linear, sim_opt);
      } catch (const InputError&) {
        throw InputError(label, 0, "ommatidia",
                         "the fitted constants give a model eye of more than " +
                             std::to_string(kMaxSimulatedOmmatidia) +
                             " ommatidia (angles far below any bee's); the eye does not fit the zone model");
      }
      std::vector<Direction> sd;
      for (const Ommatidium& om : sim_eye.ommatidia) sd.push_back({om.azimuth_deg, om.elevation_deg});
      const std::vector<LatticeMoments> sm = lattice_moments(sd);
      std::vector<std::array<double, 2>> ratio(sd.size(), {0, 0});  // (simulated - predicted) / (xx + yy)
      std::vector<Vec3> sv;
      std::vector<std::size_t> si;
      for (std::size_t j = 0; j < sd.size(); ++j) {
        if (!sm[j].interior) continue;
        const auto h = horizontal_angle_deg(zone_of(sd[j].azimuth_deg, sd[j].elevation_deg), sd[j].azimuth_deg,
                                            sd[j].elevation_deg, sim.angles, opt);
        if (!h || !(*h > 0)) continue;
        const LatticeMoments p = predicted_lattice_moments(*h, row_distance_deg(sim.angles, sd[j].elevation_deg));
        const double scale = p.xx + p.yy;
        if (!(scale > 0)) continue;
        ratio[j] = {(sm[j].xx - p.xx) / scale, (sm[j].yy - p.yy) / scale};
        sv.push_back(unit(sd[j].azimuth_deg, sd[j].elevation_deg));
        si.push_back(j);
      }
      if (sv.empty()) break;
      for (Target& t : targets) {
        const Vec3 tv = unit(t.a, t.e);
        std::size_t best = 0;
        double best_c = -2;
        for (std::size_t k = 0; k < sv.size(); ++k) {
          const double c = dot(tv, sv[k]);
          if (c > best_c) best_c = c, best = k;
        }
        t.correction = ratio[si[best]];
      }
    }
    ceres::Problem problem;
    for (const Target& t : targets) {
      auto* cost = new ceres::NumericDiffCostFunction<MomentResidual, ceres::CENTRAL, 2, 5>(
          new MomentResidual(&t, &opt));
      problem.AddResidualBlock(cost, new ceres::HuberLoss(o.loss_scale), g.data());
    }
    for (int k = 0; k < 5; ++k) {
      problem.SetParameterLowerBound(g.data(), k, kLowerBoundDeg);
      problem.SetParameterUpperBound(g.data(), k, kUpperBoundDeg);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.logging_type = ceres::SILENT;
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.num_threads = 2;
    ceres::Solve(so, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable())
      throw InputError(label, 0, "ommatidia", "the fit failed: " + summary.message);
    if (initial_cost < 0) initial_cost = summary.initial_cost;
    iterations += static_cast<int>(summary.iterations.size());
    converged = converged && summary.termination_type == ceres::CONVERGENCE;
    if (round + 1 == kCorrectionRounds) {
      // Standard errors from the Gauss-Newton covariance at the solution,
      // scaled by the residual variance; rank-deficient directions (constants
      // the eye does not determine) come out as infinite.
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;
      co.min_reciprocal_condition_number = 1e-12;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks = {{g.data(), g.data()}};
      const std::size_t n_res = 2 * targets.size();
      if (n_res > 5 && summary.IsSolutionUsable() && cov.Compute(blocks, &problem)) {
        double c[25];
        cov.GetCovarianceBlock(g.data(), g.data(), c);
        const double var = 2.0 * summary.final_cost / static_cast<double>(n_res - 5);
        // The pseudo-inverse gives 0 in directions the data do not see, and a
        // constant on a bound is not determined either: both are infinite.
        for (int k = 0; k < 5; ++k) {
          const bool at_bound = g[k] <= kLowerBoundDeg + 1e-9 || g[k] >= kUpperBoundDeg - 1e-9;
          std_error[k] = c[6 * k] > 1e-18 && !at_bound ? std::sqrt(c[6 * k] * var) : kInf;
        }
      }
    }
  }

  SpeciesFit fit;
  fit.standard_error_deg = std_error;
  fit.fitted = {g[0], g[1], g[2], g[3], g[4]};
  fit.ommatidia = eye.size();
  fit.used = targets.size();
  fit.initial_cost = initial_cost;
  fit.final_cost = summary.final_cost;
  fit.iterations = iterations;
  fit.converged = converged;
  double ss = 0;
  std::size_t nres = 0;
  for (const Target& t : targets) {
    double r[2];
    if (MomentResidual(&t, &opt)(g.data(), r)) {
      ss += r[0] * r[0] + r[1] * r[1];
      nres += 2;
    }
  }
  fit.rms_relative_residual = nres ? std::sqrt(ss / static_cast<double>(nres)) : 0.0;

  Species sp;
  sp.name = name;
  sp.source = source;
  sp.angles = fit.fitted;
  sp.acceptance_deg = acceptance_deg;
  BorderTables border = outline_border(eye, o.border_band_deg, label);
  // Push the outline outwards by half a local spacing: the routine ends a row
  // within one step of the border.
  auto widen = [&](BorderTable& t, double sign) {
    for (std::size_t i = 1; i + 1 < t.points.size(); ++i) {
      BorderPoint& p = t.points[i];
      const int zone = sign > 0 ? (p.elevation_deg >= 0 ? 1 : 2) : (p.elevation_deg <= 0 ? 3 : 4);
      const auto h = horizontal_angle_deg(zone, p.azimuth_deg, p.elevation_deg, sp.angles, opt);
      if (!h) continue;
      const auto step = azimuth_step_deg(*h / 2, p.elevation_deg, kDegToRad);
      if (step) p.azimuth_deg += sign * *step;
    }
  };
  widen(border.lateral, +1);
  widen(border.frontal, -1);
  sp.lateral = std::move(border.lateral);
  sp.frontal = std::move(border.frontal);
  sp.pole_guard_deg = std::min(90.0, std::max(std::fabs(sp.lateral.min_elevation_deg()),
                                              std::fabs(sp.lateral.max_elevation_deg())));
  sp.lateral_outside_deg = 0.0;
  sp.frontal_outside_deg = 0.0;
  validate_species(sp, label);
  fit.species = std::move(sp);
  return fit;
}

std::string species_to_json(const Species& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["source"] = s.source;
  j["interommatidial_deg"] = {{"h_min", s.angles.h_min_deg}, {"h_mid", s.angles.h_mid_deg},
                              {"h_max", s.angles.h_max_deg}, {"v_min", s.angles.v_min_deg},
                              {"v_max", s.angles.v_max_deg}};
  j["pole_guard_deg"] = s.pole_guard_deg;
  j["acceptance_deg"] = s.acceptance_deg;
  auto pts = [](const BorderTable& t) {
    nlohmann::json a = nlohmann::json::array();
    for (const BorderPoint& p : t.points) a.push_back({p.elevation_deg, p.azimuth_deg});
    return a;
  };
  j["border"] = {{"lateral", pts(s.lateral)},
                 {"frontal", pts(s.frontal)},
                 {"lateral_outside_deg", s.lateral_outside_deg},
                 {"frontal_outside_deg", s.frontal_outside_deg}};
  if (!s.receptors.empty()) {
    nlohmann::ordered_json rs = nlohmann::ordered_json::array();
    for (const auto& r : s.receptors) {
      nlohmann::ordered_json o;
      o["name"] = r.name;
      if (r.lambda_max_nm) o["lambda_max_nm"] = *r.lambda_max_nm;
      if (r.table_csv) o["sensitivity"] = *r.table_csv;
      rs.push_back(o);
    }
    j["receptors"] = rs;
    if (!s.receptors_source.empty()) j["receptors_source"] = s.receptors_source;
  }
  return j.dump(2) + "\n";
}

}  // namespace beeview::eye
