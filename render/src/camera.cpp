#include "beeview/render/camera.h"

#include <cmath>
#include <string>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/render/directions.h"

namespace beeview::render {
namespace {
constexpr double kMaxPixels = 1e8;

void require_finite(const Eigen::Vector3d& v, const char* field) {
  if (!v.allFinite()) throw InputError("", 0, field, "must be three finite numbers");
}
void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw InputError("", 0, field, "must be a finite number");
}
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * kDegToRad, axis.normalized()).toRotationMatrix();
}
}  // namespace

Eigen::Vector3d unit_vector(const Eigen::Vector3d& v) {
  const double scale = v.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) return Eigen::Vector3d::Zero();
  return (v / scale).normalized();  // components in [-1, 1]: the norm neither overflows nor underflows
}

void Pose::set_position(const Eigen::Vector3d& p) {
  require_finite(p, "position");
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
    throw InputError("", 0, "position", "must be within 1e9 m of the scene origin on every axis");
  position_ = p;
}

void Pose::set_direction(const Eigen::Vector3d& direction, const Eigen::Vector3d& up) {
  require_finite(direction, "direction");
  require_finite(up, "up");
  if (!(direction.cwiseAbs().maxCoeff() > 0)) throw InputError("", 0, "direction", "must not be the zero vector");
  const Eigen::Vector3d f = unit_vector(direction);
  // Up hints in order of preference; the first not parallel to f is used.
  const Eigen::Vector3d hints[] = {unit_vector(up), rotation_.col(1), -Eigen::Vector3d::UnitZ(),
                                   Eigen::Vector3d::UnitX()};
  for (const auto& hint : hints) {
    if (!(hint.norm() > 0)) continue;
    const Eigen::Vector3d r = f.cross(hint);
    if (r.norm() < 1e-9) continue;
    const Eigen::Vector3d right = r.normalized();
    const Eigen::Vector3d u = right.cross(f);
    rotation_.col(0) = right;
    rotation_.col(1) = u.normalized();
    rotation_.col(2) = -f;
    return;
  }
}

void Pose::look_at(const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  require_finite(target, "look_at");
  if (target.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
    throw InputError("", 0, "look_at", "must be within 1e9 m of the scene origin on every axis");
  if ((target - position_).cwiseAbs().maxCoeff() == 0)
    throw InputError("", 0, "look_at", "target equals the camera position");
  set_direction(target - position_, up);
}

void Pose::yaw(double degrees) {
  require_finite(degrees, "yaw");
  rotation_ = axis_rotation(up(), degrees) * rotation_;
}
void Pose::pitch(double degrees) {
  require_finite(degrees, "pitch");
  rotation_ = axis_rotation(right(), degrees) * rotation_;
}
void Pose::roll(double degrees) {
  require_finite(degrees, "roll");
  // Positive: right side down, i.e. a rotation about the backward axis by -degrees.
  rotation_ = axis_rotation(forward(), degrees) * rotation_;
}

void Pose::set_rotation(const Eigen::Matrix3d& m) {
  if (!m.allFinite() || !(m.transpose() * m).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      std::fabs(m.determinant() - 1) > 1e-9)
    throw InputError("", 0, "rotation", "must be a proper rotation matrix");
  rotation_ = m;
}

// ---------------------------------------------------------------- pinhole

void PinholeCamera::validate() const {
  if (width < 1) throw InputError("", 0, "width", "must be at least 1 pixel");
  if (height < 1) throw InputError("", 0, "height", "must be at least 1 pixel");
  if (static_cast<double>(width) * height > kMaxPixels)
    throw InputError("", 0, "width", "image larger than 100 megapixels");
  const double fov = hfov_deg > 0 ? hfov_deg : vfov_deg;
  if (!std::isfinite(fov) || !(fov > 0) || !(fov < 180))
    throw InputError("", 0, hfov_deg > 0 ? "hfov" : "vfov", "must be in (0, 180) degrees");
}

double PinholeCamera::tan_half_h() const {
  return hfov_deg > 0 ? std::tan(hfov_deg * kDegToRad / 2)
                      : std::tan(vfov_deg * kDegToRad / 2) * width / static_cast<double>(height);
}
double PinholeCamera::tan_half_v() const {
  return hfov_deg > 0 ? std::tan(hfov_deg * kDegToRad / 2) * height / static_cast<double>(width)
                      : std::tan(vfov_deg * kDegToRad / 2);
}

Eigen::Vector3d PinholeCamera::direction(int x, int y) const {
  const double px = (2 * (x + 0.5) / width - 1) * tan_half_h();
  const double py = (1 - 2 * (y + 0.5) / height) * tan_half_v();
  return Eigen::Vector3d(px, py, -1).normalized();
}

// ---------------------------------------------------------------- panoramic

void PanoramicCamera::validate() const {
  if (width < 1) throw InputError("", 0, "width", "must be at least 1 pixel");
  if (!std::isfinite(hfov_deg) || !(hfov_deg > 0) || hfov_deg > 360)
    throw InputError("", 0, "hfov", "must be in (0, 360] degrees");
  if (!std::isfinite(vfov_deg) || !(vfov_deg > 0) || vfov_deg > 180)
    throw InputError("", 0, "vfov", "must be in (0, 180] degrees");
  const double rows = std::round(width * vfov_deg / hfov_deg);
  if (rows < 1) throw InputError("", 0, "width", "gives an image less than 1 pixel high");
  if (rows * width > kMaxPixels) throw InputError("", 0, "width", "image larger than 100 megapixels");
}

int PanoramicCamera::height() const { return static_cast<int>(std::lround(width * vfov_deg / hfov_deg)); }
double PanoramicCamera::azimuth_deg(int x) const { return -hfov_deg / 2 + (x + 0.5) * hfov_deg / width; }
double PanoramicCamera::elevation_deg(int y) const { return vfov_deg / 2 - (y + 0.5) * vfov_deg / height(); }
Eigen::Vector3d PanoramicCamera::direction(int x, int y) const {
  return direction_from_angles(azimuth_deg(x), elevation_deg(y));
}

}  // namespace beeview::render
