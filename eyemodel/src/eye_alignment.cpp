// Alignment of a real (.eye) eye to the model frame: see eye_alignment.h.
#include "beeview/eyemodel/eye_alignment.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/jet.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

#include "beeview/core/angles.h"
#include "beeview/eyemodel/eye_metrics.h"
#include "beeview/core/input_error.h"

namespace beeview::eye {
namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Wraps x (degrees) into [lo, lo + 360).
double wrap_deg(double x, double lo) {
  double r = std::fmod(x - lo, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r = 0.0;  // fmod rounding
  return lo + r;
}

Vec3 rotate_x(const Vec3& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]};
}

Vec3 mirror_x(const Vec3& v) { return {-v[0], v[1], v[2]}; }

// The real directions used by the fit: the right eye as read and the left eye
// mirrored (x -> -x), both in the file frame.
struct SplitEye {
  std::vector<Vec3> right, left;  // file frame, unit
  std::vector<double> right_acc_deg, left_acc_deg;
  std::vector<std::size_t> right_record, left_record;
};

SplitEye split_eye(const std::vector<EyeFileOmmatidium>& eye, const std::string& label) {
  SplitEye s;
  for (std::size_t i = 0; i < eye.size(); ++i) {
    const auto& o = eye[i];
    const std::string where = "record " + std::to_string(i + 1);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(o.position_mm[k])) throw InputError(label, 0, where, "lens position is not finite");
      if (!std::isfinite(o.direction[k])) throw InputError(label, 0, where, "axis direction is not finite");
    }
    if (!std::isfinite(o.acceptance_rad) || !(o.acceptance_rad > 0) || !(o.acceptance_rad < kPi))
      throw InputError(label, 0, where, "acceptance angle must be finite and in (0, pi) radians");
    const Vec3 d = {o.direction[0], o.direction[1], o.direction[2]};
    const double len = norm(d);
    if (!(len > 1e-9)) throw InputError(label, 0, where, "zero-length axis direction");
    if (o.position_mm[0] == 0.0)
      throw InputError(label, 0, where, "lens exactly at x = 0: cannot tell the right eye from the left");
    const Vec3 u = {d[0] / len, d[1] / len, d[2] / len};
    if (o.position_mm[0] > 0) {
      s.right.push_back(u);
      s.right_acc_deg.push_back(o.acceptance_rad / kDegToRad);
      s.right_record.push_back(i);
    } else {
      s.left.push_back(mirror_x(u));
      s.left_acc_deg.push_back(o.acceptance_rad / kDegToRad);
      s.left_record.push_back(i);
    }
  }
  if (s.right.empty())
    throw InputError(label, 0, "eye", "no ommatidia with lens x > 0 (the right eye is missing)");
  if (s.left.empty())
    throw InputError(label, 0, "eye", "no ommatidia with lens x < 0 (the left eye is missing)");
  return s;
}

// The reference directions as unit vectors; errors name `label` (the eye being aligned).
std::vector<Vec3> reference_vectors(const std::vector<Direction>& reference, const std::string& label) {
  if (reference.empty()) throw InputError(label, 0, "reference", "the reference eye has no ommatidia");
  std::vector<Vec3> out;
  out.reserve(reference.size());
  for (std::size_t j = 0; j < reference.size(); ++j) {
    const auto& d = reference[j];
    if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg))
      throw InputError(label, 0, "reference", "direction " + std::to_string(j + 1) + " is not finite");
    out.push_back(direction_to_vector(d));
  }
  return out;
}

void check_options(const AlignmentOptions& o, const std::string& label) {
  auto bad = [&](const std::string& what) { throw InputError(label, 0, "options", what); };
  if (!std::isfinite(o.start_pitch_deg)) bad("start_pitch_deg must be finite");
  if (o.sigma_schedule_deg.empty()) bad("sigma_schedule_deg is empty");
  for (double s : o.sigma_schedule_deg)
    if (!std::isfinite(s) || !(s > 0) || !(s <= 45)) bad("every sigma must be in (0, 45] degrees");
  if (!std::isfinite(o.outlier_weight) || !(o.outlier_weight > 0) || !(o.outlier_weight < 1))
    bad("outlier_weight must be in (0, 1)");
  if (!std::isfinite(o.kernel_cutoff_sigmas) || !(o.kernel_cutoff_sigmas >= 2) || !(o.kernel_cutoff_sigmas <= 10))
    bad("kernel_cutoff_sigmas must be in [2, 10]");
  if (o.max_outer_iterations < 1) bad("max_outer_iterations must be >= 1");
  if (o.max_solver_iterations < 1) bad("max_solver_iterations must be >= 1");
}

// The soft objective: mean over real directions of
//   l(y) = -log((1 - w) C_k / N * sum_j K(y . m_j) + w / (4 pi)),
// K(c) = exp(k (c - 1)) - K_cut (1 + k (c - c_cut)) for c >= c_cut, else 0,
// K_cut = exp(k (c_cut - 1)): the vMF kernel minus its tangent at the cutoff,
// so that it vanishes there with its slope (C1: no kinks for the line search)
// and the value does not depend on which extra candidates a list holds.
class SoftObjective {
 public:
  SoftObjective(const std::vector<Vec3>* reference, const DirectionIndex* index, double sigma_deg,
                double cutoff_sigmas, double outlier_weight)
      : ref_(reference), index_(index), w_(outlier_weight) {
    const double s = sigma_deg * kDegToRad;
    kappa_ = 1.0 / (s * s);
    cutoff_deg_ = cutoff_sigmas * sigma_deg;
    cos_cut_ = std::cos(std::min(cutoff_deg_, 180.0) * kDegToRad);
    k_cut_ = std::exp(kappa_ * (cos_cut_ - 1.0));
    // vMF normaliser on the unit sphere: kappa / (2 pi (1 - exp(-2 kappa))).
    const double denom = 2 * kPi * (-std::expm1(-2 * kappa_));
    norm_ = (1 - w_) * kappa_ / denom / static_cast<double>(reference->size());
    uniform_ = w_ / (4 * kPi);
  }

  double cutoff_deg() const { return cutoff_deg_; }

  // Candidate reference directions of y: all within cutoff + margin.
  void candidates(const Vec3& y, double margin_deg, std::vector<std::size_t>& out) const {
    out.clear();
    index_->within(y, std::min(cutoff_deg_ + margin_deg, 180.0), out);
  }

  // l(y) and dl/dy (gradient in R^3).
  double loss(const Vec3& y, const std::vector<std::size_t>& cand, Vec3* grad) const {
    double sum = 0;
    Vec3 g = {0, 0, 0};
    for (std::size_t j : cand) {
      const Vec3& m = (*ref_)[j];
      const double c = dot(m, y);
      if (c < cos_cut_) continue;
      const double e = std::exp(kappa_ * (c - 1.0));
      sum += e - k_cut_ * (1.0 + kappa_ * (c - cos_cut_));
      if (grad) {
        const double de = e - k_cut_;  // d/dc of the term, / kappa
        g[0] += de * m[0];
        g[1] += de * m[1];
        g[2] += de * m[2];
      }
    }
    const double p = norm_ * std::max(sum, 0.0) + uniform_;  // > 0: uniform_ > 0
    if (grad) {
      const double f = -norm_ * kappa_ / p;
      *grad = {f * g[0], f * g[1], f * g[2]};
    }
    return -std::log(p);
  }

 private:
  const std::vector<Vec3>* ref_;
  const DirectionIndex* index_;
  double w_, kappa_ = 0, cutoff_deg_ = 0, cos_cut_ = 0, k_cut_ = 0, norm_ = 0, uniform_ = 0;
};

// Real directions (file frame) with flags: mirrored = from the left eye.
struct RealSet {
  std::vector<Vec3> x;
  std::vector<char> mirrored;
};

RealSet real_set(const SplitEye& s) {
  RealSet r;
  for (const auto& v : s.right) r.x.push_back(v), r.mirrored.push_back(0);
  for (const auto& v : s.left) r.x.push_back(v), r.mirrored.push_back(1);
  return r;
}

// Rotation of real direction i by the parameters: 1 parameter = pitch (rad)
// about x; 3 = angle-axis vector (rad), mirrored (left-eye) directions get the
// mirrored rotation (wx, -wy, -wz). Returns y and dy/dparam (3 x n, row-major by
// component: jac[c * n + p]).
Vec3 apply(const double* p, int n, const Vec3& x, bool mirrored, double* jac) {
  if (n == 1) {
    const Vec3 y = rotate_x(x, p[0]);
    if (jac) {  // d/dt R_x(t) x = e_x cross y
      jac[0] = 0;
      jac[1] = -y[2];
      jac[2] = y[1];
    }
    return y;
  }
  using J = ceres::Jet<double, 3>;
  // Mirrored (left-eye) directions turn by (wx, -wy, -wz): d(sgn p)/dp = sgn.
  const double sgn = mirrored ? -1.0 : 1.0;
  J wj[3] = {J(p[0], 0), J(sgn * p[1], 1), J(sgn * p[2], 2)};
  wj[1].v[1] = sgn;
  wj[2].v[2] = sgn;
  const J xj[3] = {J(x[0]), J(x[1]), J(x[2])};
  J yj[3];
  ceres::AngleAxisRotatePoint(wj, xj, yj);
  if (jac)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) jac[c * 3 + k] = yj[c].v[k];
  return {yj[0].a, yj[1].a, yj[2].a};
}

Vec3 apply_plain(const double* p, int n, const Vec3& x, bool mirrored) { return apply(p, n, x, mirrored, nullptr); }

// The work of an evaluation is split into a fixed number of chunks (so that
// the sums are the same on every machine), run on up to kChunks threads.
constexpr std::size_t kChunks = 4;
template <class F>
void parallel_chunks(std::size_t n, const F& f, std::size_t min_parallel = 2000) {
  auto range = [&](std::size_t c) { return std::pair<std::size_t, std::size_t>{n * c / kChunks, n * (c + 1) / kChunks}; };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = n < min_parallel ? 1 : std::min<std::size_t>(kChunks, hw);
  if (threads <= 1) {
    for (std::size_t c = 0; c < kChunks; ++c) f(range(c).first, range(c).second, c);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](std::size_t t) {
    try {
      for (std::size_t c = t; c < kChunks; c += threads) f(range(c).first, range(c).second, c);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

class AlignmentFunction final : public ceres::FirstOrderFunction {
 public:
  AlignmentFunction(const RealSet* real, const SoftObjective* obj, const std::vector<std::vector<std::size_t>>* cand,
                    int n)
      : real_(real), obj_(obj), cand_(cand), n_(n) {}

  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    const std::size_t m = real_->x.size();
    std::array<std::array<double, 4>, kChunks> part{};  // per chunk: cost, gradient
    parallel_chunks(m, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
      double total = 0;
      double g[3] = {0, 0, 0};
      double jac[9];
      for (std::size_t i = begin; i < end; ++i) {
        const Vec3 y = apply(p, n_, real_->x[i], real_->mirrored[i] != 0, gradient ? jac : nullptr);
        Vec3 gy;
        total += obj_->loss(y, (*cand_)[i], gradient ? &gy : nullptr);
        if (gradient)
          for (int k = 0; k < n_; ++k) g[k] += gy[0] * jac[0 * n_ + k] + gy[1] * jac[1 * n_ + k] + gy[2] * jac[2 * n_ + k];
      }
      part[chunk] = {total, g[0], g[1], g[2]};
    });
    double total = 0, g[3] = {0, 0, 0};
    for (const auto& c : part) {  // fixed order: the same sums on every machine
      total += c[0];
      for (int k = 0; k < 3; ++k) g[k] += c[k + 1];
    }
    *cost = total / static_cast<double>(m);
    if (!std::isfinite(*cost)) return false;
    if (gradient)
      for (int k = 0; k < n_; ++k) gradient[k] = g[k] / static_cast<double>(m);
    return true;
  }
  int NumParameters() const override { return n_; }

 private:
  const RealSet* real_;
  const SoftObjective* obj_;
  const std::vector<std::vector<std::size_t>>* cand_;
  int n_;
};

// Largest displacement (degrees) of any direction between two parameter vectors.
double rotation_change_deg(const double* a, const double* b, int n) {
  if (n == 1) return std::fabs(a[0] - b[0]) / kDegToRad;
  // Relative rotation angle of R(a) R(b)^T, bounded for both the plain and the
  // mirrored parameterisation (the same angle).
  double Ra[9], Rb[9];
  ceres::AngleAxisToRotationMatrix(a, Ra);  // column-major
  ceres::AngleAxisToRotationMatrix(b, Rb);
  double tr = 0;  // trace(Ra^T Rb) = sum of elementwise products
  for (int k = 0; k < 9; ++k) tr += Ra[k] * Rb[k];
  const double c = std::clamp((tr - 1) / 2, -1.0, 1.0);
  return std::acos(c) / kDegToRad;
}

struct FitResult {
  int iterations = 0, outer = 0;
  bool converged = true;
  double objective = 0;
};

// Annealed, re-matched fit of n parameters (1 or 3) in place.
FitResult fit(const RealSet& real, const std::vector<Vec3>& ref, const DirectionIndex& index,
              const AlignmentOptions& o, int n, double* params) {
  FitResult r;
  std::vector<std::vector<std::size_t>> cand(real.x.size());
  for (double sigma : o.sigma_schedule_deg) {
    const SoftObjective obj(&ref, &index, sigma, o.kernel_cutoff_sigmas, o.outlier_weight);
    const double margin_deg = std::max(sigma, 1.5);
    bool level_ok = false;
    for (int outer = 0; outer < o.max_outer_iterations; ++outer) {
      ++r.outer;
      parallel_chunks(real.x.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i)
          obj.candidates(apply_plain(params, n, real.x[i], real.mirrored[i] != 0), margin_deg, cand[i]);
      });
      double start[3] = {params[0], n == 3 ? params[1] : 0, n == 3 ? params[2] : 0};
      ceres::GradientProblemSolver::Options so;
      so.line_search_direction_type = ceres::BFGS;
      so.max_num_iterations = o.max_solver_iterations;
      // The objective is flat (real eyes: ~1e-3 nats over 10 degrees), so
      // stop on the gradient, not on the cost change.
      so.function_tolerance = 1e-15;
      so.gradient_tolerance = 1e-7;
      so.parameter_tolerance = 1e-12;
      so.logging_type = ceres::SILENT;
      so.minimizer_progress_to_stdout = false;
      ceres::GradientProblem problem(new AlignmentFunction(&real, &obj, &cand, n));
      ceres::GradientProblemSolver::Summary summary;
      ceres::Solve(so, problem, params, &summary);
      r.iterations += static_cast<int>(summary.iterations.size());
      for (int k = 0; k < n; ++k)
        if (!std::isfinite(params[k])) throw std::runtime_error("eye alignment: the solver produced a non-finite rotation");
      r.objective = summary.final_cost;
      const bool solver_ok = summary.termination_type == ceres::CONVERGENCE;
      if (rotation_change_deg(params, start, n) <= margin_deg) {
        level_ok = solver_ok;
        break;
      }
    }
    r.converged = r.converged && level_ok;
  }
  return r;
}

// Largest angle from a direction of one eye to the nearest mirrored
// direction of the other (both ways; file frame).
double mirror_asymmetry_deg(const SplitEye& split) {
  const DirectionIndex left_index(split.left);  // the left eye is stored mirrored
  const DirectionIndex right_index(split.right);
  double a = 0;
  for (const auto& v : split.right) a = std::max(a, left_index.nearest(v).second);
  for (const auto& v : split.left) a = std::max(a, right_index.nearest(v).second);
  return a;
}

constexpr double kSymmetricDeg = 1e-9;
bool is_mirror_symmetric(const SplitEye& split) {
  return split.left.size() == split.right.size() && mirror_asymmetry_deg(split) <= kSymmetricDeg;
}

double wrap_pitch_deg(double deg) {
  double p = wrap_deg(deg, -180.0);
  if (p == -180.0) p = 180.0;
  return p;
}

}  // namespace

std::array<double, 3> direction_to_vector(const Direction& d) {
  if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg))
    throw InputError("", 0, "direction", "azimuth and elevation must be finite");
  const double a = d.azimuth_deg * kDegToRad, e = d.elevation_deg * kDegToRad;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

Direction vector_to_direction(const std::array<double, 3>& v, double azimuth_min_deg) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(azimuth_min_deg))
    throw InputError("", 0, "direction", "vector components must be finite");
  const double horizontal = std::hypot(v[0], v[2]);
  if (!(horizontal > 0) && !(std::fabs(v[1]) > 0)) throw InputError("", 0, "direction", "zero-length vector");
  const double e = std::atan2(v[1], horizontal) / kDegToRad;
  const double a = horizontal > 0 ? std::atan2(v[0], -v[2]) / kDegToRad : 0.0;
  return {wrap_deg(a, azimuth_min_deg), e};
}

double angle_between_deg(const Direction& a, const Direction& b) {
  return angle_between_deg(direction_to_vector(a), direction_to_vector(b));
}

std::vector<Direction> mirror_directions(const std::vector<Direction>& directions, double azimuth_min_deg) {
  if (!std::isfinite(azimuth_min_deg)) throw InputError("", 0, "direction", "azimuth_min_deg must be finite");
  std::vector<Direction> out;
  out.reserve(directions.size());
  for (const auto& d : directions) {
    if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg))
      throw InputError("", 0, "direction", "azimuth and elevation must be finite");
    out.push_back({wrap_deg(-d.azimuth_deg, azimuth_min_deg), d.elevation_deg});
  }
  return out;
}

std::vector<EyeFileOmmatidium> rotate_eye_records_about_x(const std::vector<EyeFileOmmatidium>& eye,
                                                          double pitch_deg) {
  if (!std::isfinite(pitch_deg)) throw InputError("", 0, "pitch_deg", "must be finite");
  std::vector<EyeFileOmmatidium> out = eye;
  for (auto& o : out) {
    const Vec3 p = rotate_x({o.position_mm[0], o.position_mm[1], o.position_mm[2]}, pitch_deg * kDegToRad);
    const Vec3 d = rotate_x({o.direction[0], o.direction[1], o.direction[2]}, pitch_deg * kDegToRad);
    o.position_mm = {p[0], p[1], p[2]};
    o.direction = {d[0], d[1], d[2]};
  }
  return out;
}

AlignedEye align_eye_file(const std::vector<EyeFileOmmatidium>& eye, const std::vector<Direction>& reference_right_eye,
                          const std::string& label, const AlignmentOptions& options) {
  check_options(options, label);
  const SplitEye split = split_eye(eye, label);
  const std::vector<Vec3> ref = reference_vectors(reference_right_eye, label);
  const DirectionIndex index(ref);
  const RealSet real = real_set(split);

  AlignedEye out;
  out.label = label;
  out.final_sigma_deg = options.sigma_schedule_deg.back();

  out.mirror_asymmetry_deg = mirror_asymmetry_deg(split);

  // The pitch. A rotation about x commutes with the mirror, so for a
  // mirror-symmetric file (asymmetry <= 1e-9 degrees) the mirrored left eye
  // repeats the right eye's terms exactly: the right eye alone gives the same
  // objective at half the cost.
  RealSet right_only;
  for (const auto& v : split.right) right_only.x.push_back(v), right_only.mirrored.push_back(0);
  const bool symmetric = out.mirror_asymmetry_deg <= kSymmetricDeg && split.left.size() == split.right.size();
  double pitch = options.start_pitch_deg * kDegToRad;
  const FitResult f1 = fit(symmetric ? right_only : real, ref, index, options, 1, &pitch);
  out.pitch_deg = wrap_pitch_deg(pitch / kDegToRad);
  {
    // Curvature of the final objective by central differences (h = 0.5 deg)
    // and the Laplace standard error 1 / sqrt(N f'').
    const RealSet& used = symmetric ? right_only : real;
    const SoftObjective obj(&ref, &index, options.sigma_schedule_deg.back(), options.kernel_cutoff_sigmas,
                            options.outlier_weight);
    std::vector<std::size_t> cand;
    auto value_at = [&](double p_rad) {
      double sum = 0;
      for (const auto& x : used.x) {
        const Vec3 y = rotate_x(x, p_rad);
        obj.candidates(y, 0.0, cand);
        sum += obj.loss(y, cand, nullptr);
      }
      return sum / static_cast<double>(used.x.size());
    };
    const double h = 0.5 * kDegToRad;
    const double f0 = value_at(pitch), fp = value_at(pitch + h), fm = value_at(pitch - h);
    out.pitch_curvature_per_rad2 = (fp - 2 * f0 + fm) / (h * h);
    out.pitch_standard_error_deg =
        out.pitch_curvature_per_rad2 > 0
            ? 1.0 / std::sqrt(static_cast<double>(used.x.size()) * out.pitch_curvature_per_rad2) / kDegToRad
            : std::numeric_limits<double>::infinity();
  }
  out.iterations = f1.iterations;
  out.outer_iterations = f1.outer;
  out.converged = f1.converged;
  out.objective = f1.objective;

  // The 3-DOF check, from the same pitch start with yaw/roll deliberately off.
  if (options.fit_3dof_check) {
    double w[3] = {options.start_pitch_deg * kDegToRad, 3.0 * kDegToRad, -3.0 * kDegToRad};
    const FitResult f3 = fit(real, ref, index, options, 3, w);
    out.rotation_vector_3dof_deg = {w[0] / kDegToRad, w[1] / kDegToRad, w[2] / kDegToRad};
    out.yaw_roll_3dof_deg = std::hypot(w[1], w[2]) / kDegToRad;
    out.iterations_3dof = f3.iterations;
    out.converged_3dof = f3.converged;
  }

  // Aligned directions, mismatch to the reference, mirror asymmetry.
  const double pr = out.pitch_deg * kDegToRad;
  std::vector<double> mismatch;
  mismatch.reserve(real.x.size());
  for (std::size_t i = 0; i < split.right.size(); ++i) {
    const Vec3 y = rotate_x(split.right[i], pr);
    out.right_eye.push_back(vector_to_direction(y, -90.0));
    mismatch.push_back(index.nearest(y).second);
  }
  for (std::size_t i = 0; i < split.left.size(); ++i) {
    const Vec3 y = rotate_x(split.left[i], pr);  // mirrored left eye in the model frame
    mismatch.push_back(index.nearest(y).second);
    out.left_eye.push_back(vector_to_direction(mirror_x(y), -270.0));
  }
  out.right_acceptance_deg = split.right_acc_deg;
  out.left_acceptance_deg = split.left_acc_deg;
  out.right_record = split.right_record;
  out.left_record = split.left_record;
  double ss = 0;
  for (double m : mismatch) ss += m * m;
  out.rms_mismatch_deg = std::sqrt(ss / static_cast<double>(mismatch.size()));
  std::vector<double> sorted = mismatch;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(mid), sorted.end());
  double median = sorted[mid];
  if (sorted.size() % 2 == 0) {
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + static_cast<long>(mid));
    median = 0.5 * (median + lower);
  }
  out.median_mismatch_deg = median;
  return out;
}

AlignmentProfile alignment_profile(const std::vector<EyeFileOmmatidium>& eye,
                                   const std::vector<Direction>& reference_right_eye, const std::string& label,
                                   const std::vector<double>& pitches_deg, double sigma_deg, double cauchy_scale_deg,
                                   double outlier_weight) {
  AlignmentOptions o;
  o.sigma_schedule_deg = {sigma_deg};
  o.outlier_weight = outlier_weight;
  check_options(o, label);
  if (!std::isfinite(cauchy_scale_deg) || !(cauchy_scale_deg > 0))
    throw InputError(label, 0, "options", "cauchy_scale_deg must be positive");
  const SplitEye split = split_eye(eye, label);
  const std::vector<Vec3> ref = reference_vectors(reference_right_eye, label);
  const DirectionIndex index(ref);
  RealSet real = real_set(split);
  if (is_mirror_symmetric(split)) {  // the mirrored left eye repeats the right eye's terms
    real = RealSet{};
    for (const auto& v : split.right) real.x.push_back(v), real.mirrored.push_back(0);
  }
  const SoftObjective obj(&ref, &index, sigma_deg, o.kernel_cutoff_sigmas, outlier_weight);
  for (double p : pitches_deg)
    if (!std::isfinite(p)) throw InputError(label, 0, "options", "profile pitches must be finite");
  AlignmentProfile prof;
  const std::size_t np = pitches_deg.size();
  prof.pitch_deg = pitches_deg;
  prof.soft_objective.assign(np, 0.0);
  prof.hard_icp_cauchy_deg2.assign(np, 0.0);
  const double s2 = cauchy_scale_deg * cauchy_scale_deg;
  parallel_chunks(
      np,
      [&](std::size_t begin, std::size_t end, std::size_t) {
        std::vector<std::size_t> cand;
        for (std::size_t k = begin; k < end; ++k) {
          double soft = 0, hard = 0;
          for (const auto& x : real.x) {
            const Vec3 y = rotate_x(x, pitches_deg[k] * kDegToRad);
            obj.candidates(y, 0.0, cand);
            soft += obj.loss(y, cand, nullptr);
            const double t = index.nearest(y).second;
            hard += s2 * std::log1p(t * t / s2);
          }
          prof.soft_objective[k] = soft / static_cast<double>(real.x.size());
          prof.hard_icp_cauchy_deg2[k] = hard / static_cast<double>(real.x.size());
        }
      },
      2);
  return prof;
}

}  // namespace beeview::eye
