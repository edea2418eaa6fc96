#include "beeview/terrain/crs.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <mutex>
#include <vector>

#include "beeview/core/input_error.h"
#include "crs_impl.h"

namespace beeview::terrain {

void ensure_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    // GDAL prints its errors to stderr by default; beeview's libraries never
    // print: errors are taken from CPLGetLastErrorMsg() into InputError.
    CPLSetErrorHandler(CPLQuietErrorHandler);
    // Rasters are read once, in strips: GDAL's block cache (5% of the RAM by
    // default) would only add its size to the peak memory of a large
    // orthophoto. GDAL_CACHEMAX, when set, is the user's choice.
    if (!CPLGetConfigOption("GDAL_CACHEMAX", nullptr)) GDALSetCacheMax64(64 << 20);
  });
}

std::string gdal_last_error() {
  const char* msg = CPLGetLastErrorMsg();
  std::string s = msg ? msg : "";
  CPLErrorReset();
  return s.empty() ? "no reason given" : s;
}

Crs::Crs(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Crs::Crs(const Crs& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Crs& Crs::operator=(const Crs& o) {
  impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
Crs::Crs(Crs&&) noexcept = default;
Crs& Crs::operator=(Crs&&) noexcept = default;
Crs::~Crs() = default;

Crs Crs::from_user_input(const std::string& text, const std::string& label, const std::string& field) {
  ensure_gdal();
  auto impl = std::make_unique<Impl>();
  CPLErrorReset();
  if (text.empty() || impl->srs.SetFromUserInput(text.c_str()) != OGRERR_NONE)
    throw InputError(label, 0, field, "unknown coordinate reference system '" + text + "' (" + gdal_last_error() + ")");
  impl->srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(impl));
}

Crs Crs::wgs84_3d() {
  ensure_gdal();
  auto impl = std::make_unique<Impl>();
  impl->srs.importFromEPSG(4979);
  impl->srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(impl));
}

Crs crs_from_ogr(const OGRSpatialReference& srs) {
  auto impl = std::make_unique<Crs::Impl>();
  impl->srs = srs;
  impl->srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(impl));
}

std::string Crs::name() const {
  const char* n = impl_->srs.GetName();
  return n ? n : "";
}

std::string Crs::code() const {
  const OGRSpatialReference& s = impl_->srs;
  auto code_of = [](const OGRSpatialReference& r, const char* key) -> std::string {
    const char* auth = r.GetAuthorityName(key);
    const char* c = r.GetAuthorityCode(key);
    return auth && c ? std::string(auth) + ":" + c : "";
  };
  if (s.IsCompound()) {
    const std::string h = code_of(s, "COMPD_CS|PROJCS").empty() ? code_of(s, "COMPD_CS|GEOGCS") : code_of(s, "COMPD_CS|PROJCS");
    const std::string v = code_of(s, "COMPD_CS|VERT_CS");
    const std::string whole = code_of(s, nullptr);
    if (!whole.empty()) return whole;
    if (!h.empty() && !v.empty()) return h + "+" + v.substr(v.find(':') + 1);
    return "";
  }
  return code_of(s, nullptr);
}

bool Crs::is_geographic() const { return impl_->srs.IsGeographic(); }

std::string Crs::vertical_name() const {
  if (!impl_->srs.IsCompound() && !impl_->srs.IsVertical()) return "";
  const char* n = impl_->srs.GetAttrValue("COMPD_CS|VERT_CS");
  return n ? n : "vertical CRS";
}

Crs Crs::horizontal() const {
  auto impl = std::make_unique<Impl>(*impl_);
  if (impl->srs.IsCompound()) impl->srs.StripVertical();
  impl->srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return Crs(std::move(impl));
}

std::string Crs::wkt() const {
  char* w = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", nullptr};
  impl_->srs.exportToWkt(&w, options);
  std::string s = w ? w : "";
  CPLFree(w);
  return s;
}

struct CrsTransform::Impl {
  std::unique_ptr<OGRCoordinateTransformation> ct;
};

CrsTransform::CrsTransform(const Crs& from, const Crs& to, const std::string& label, const std::string& field)
    : impl_(std::make_unique<Impl>()) {
  ensure_gdal();
  CPLErrorReset();
  impl_->ct.reset(OGRCreateCoordinateTransformation(&from.impl().srs, &to.impl().srs));
  if (!impl_->ct)
    throw InputError(label, 0, field,
                     "no transformation from " + from.name() + " to " + to.name() + " (" + gdal_last_error() + ")");
}
CrsTransform::CrsTransform(CrsTransform&&) noexcept = default;
CrsTransform& CrsTransform::operator=(CrsTransform&&) noexcept = default;
CrsTransform::~CrsTransform() = default;

bool CrsTransform::transform(std::size_t n, double* x, double* y, double* z) const {
  if (n == 0) return true;
  std::vector<int> ok(n, 0);
  impl_->ct->Transform(n, x, y, z, nullptr, ok.data());
  bool all = true;
  for (std::size_t i = 0; i < n; ++i) {
    const bool good = ok[i] && std::isfinite(x[i]) && std::isfinite(y[i]) && (!z || std::isfinite(z[i]));
    if (!good) {
      x[i] = y[i] = NAN;
      if (z) z[i] = NAN;
      all = false;
    }
  }
  CPLErrorReset();
  return all;
}

geo::LatLonHeight lla_from_crs(const Crs& crs, double x, double y, double z, const std::string& label,
                               const std::string& field) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    throw InputError(label, 0, field, "coordinates must be finite numbers");
  const CrsTransform t(crs, Crs::wgs84_3d(), label, field);
  double lon = x, lat = y, h = z;
  // Geographic CRSs pass any longitude through: the local frame takes [-540, 540).
  if (!t.transform(1, &lon, &lat, &h) || !(std::fabs(lat) <= 90 && lon >= -540 && lon < 540 && std::isfinite(h)))
    throw InputError(label, 0, field, "the point is outside the domain of " + crs.name());
  return {lat, lon, h};
}

}  // namespace beeview::terrain
