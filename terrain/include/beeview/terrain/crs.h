// Coordinate reference systems through GDAL/OGR and PROJ: any CRS they know
// (EPSG codes, compound horizontal + vertical CRSs, WKT), and transforms
// between them, for terrain rasters and --at-crs positions.
//
// Axis order: always the "traditional GIS" order, x = easting or longitude,
// y = northing or latitude, z = height, whatever the authority says (GDAL 3
// makes EPSG:4326 latitude-first otherwise). Heights: in the CRS's vertical
// datum when it has one (a compound CRS such as EPSG:25832+7837), else
// ellipsoidal. All double precision.
#pragma once

#include <memory>
#include <string>

#include "beeview/geo/local_frame.h"

class OGRSpatialReference;  // GDAL's, used only inside the terrain library

namespace beeview::terrain {

// Registers GDAL's drivers (once, thread-safe) and keeps GDAL from printing:
// its errors reach beeview as InputError messages.
void ensure_gdal();

class Crs {
 public:
  // "EPSG:25832", "EPSG:25832+7837", WKT or PROJJSON. Throws
  // InputError(label, 0, field, ...) for text GDAL/PROJ do not know.
  static Crs from_user_input(const std::string& text, const std::string& label, const std::string& field);
  // WGS 84 geographic 3D (EPSG:4979): longitude, latitude (degrees),
  // ellipsoidal height (metres).
  static Crs wgs84_3d();
  Crs(const Crs&);
  Crs& operator=(const Crs&);
  Crs(Crs&&) noexcept;
  Crs& operator=(Crs&&) noexcept;
  ~Crs();

  std::string name() const;            // e.g. "ETRS89 / UTM zone 32N"
  std::string code() const;            // "EPSG:25832", "EPSG:25832+7837" or "" (no authority code)
  bool is_geographic() const;          // degrees (horizontal part)
  std::string vertical_name() const;   // the vertical CRS's name, "" without one
  // The horizontal part (the vertical CRS stripped, if any).
  Crs horizontal() const;
  std::string wkt() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  friend Crs crs_from_ogr(const OGRSpatialReference& srs);
  explicit Crs(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

class CrsTransform {
 public:
  // Throws InputError(label, 0, field, ...) when PROJ has no transformation.
  CrsTransform(const Crs& from, const Crs& to, const std::string& label, const std::string& field);
  CrsTransform(CrsTransform&&) noexcept;
  CrsTransform& operator=(CrsTransform&&) noexcept;
  ~CrsTransform();
  // Transforms n points in place (z may be null: heights 0). Returns false
  // if any point failed (out of the CRS's domain); those become NaN.
  // Not thread-safe: one CrsTransform per thread.
  bool transform(std::size_t n, double* x, double* y, double* z) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The geodetic position of a point given in `crs` (x, y in its units, z in
// its vertical datum or ellipsoidal metres). Throws InputError(label, 0,
// field, ...) if it cannot be transformed.
geo::LatLonHeight lla_from_crs(const Crs& crs, double x, double y, double z, const std::string& label,
                               const std::string& field);

}  // namespace beeview::terrain
