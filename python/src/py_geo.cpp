// beeview.geo: georeferences (scene <-> WGS84 / radar) and UTM from Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "beeview/geo/georeference.h"
#include "bindings.h"
#include "numpy_util.h"

namespace beeview::python {
namespace {

py::tuple lla_tuple(const geo::LatLonHeight& p) { return py::make_tuple(p.lat_deg, p.lon_deg, p.height_m); }

std::string zone_text(const geo::UtmPosition& u) {
  return (u.zone == 0 ? std::string() : std::to_string(u.zone)) + (u.north ? "n" : "s");
}

}  // namespace

void bind_geo(py::module_& m) {
  py::class_<geo::GeoReference> g(m, "GeoReference",
                                  "Ties a scene (metres, +y up) to a WGS84 origin and the local east-north-up frame.");
  g.def_static("load", &geo::GeoReference::load, py::arg("path"), "reads a georeference JSON (scene.georef.json)");
  g.def_static(
      "parse_json", [](const std::string& text) { return geo::GeoReference::parse_json(text, "<string>"); },
      py::arg("text"));
  g.def("to_json", &geo::GeoReference::to_json);
  g.def_property_readonly("origin", [](const geo::GeoReference& r) { return lla_tuple(r.origin()); },
                          "(lat_deg, lon_deg, height_m) of the scene origin");
  g.def_property_readonly(
      "radar",
      [](const geo::GeoReference& r) -> py::object {
        if (!r.radar()) return py::none();
        return lla_tuple(*r.radar());
      },
      "(lat_deg, lon_deg, height_m) of the radar, or None");
  g.def_property_readonly("up", [](const geo::GeoReference& r) { return to_numpy(r.up()); },
                          "the scene's up vector (local vertical at the origin)");
  g.def(
      "scene_from_lla",
      [](const geo::GeoReference& r, double lat_deg, double lon_deg, double height_m) {
        return to_numpy(r.scene_from_lla({finite_arg(lat_deg, "lat_deg"), finite_arg(lon_deg, "lon_deg"),
                                          finite_arg(height_m, "height_m")}));
      },
      py::arg("lat_deg"), py::arg("lon_deg"), py::arg("height_m"), "scene position (metres) of a WGS84 point");
  g.def(
      "lla_from_scene",
      [](const geo::GeoReference& r, const py::handle& p) { return lla_tuple(r.lla_from_scene(vec3_arg(p, "position"))); },
      py::arg("position"), "(lat_deg, lon_deg, height_m) of a scene position");
  g.def(
      "scene_from_radar",
      [](const geo::GeoReference& r, double x_m, double y_m, double up_m) {
        if (!r.radar()) throw py::value_error("scene_from_radar: the georeference has no radar position");
        return to_numpy(r.scene_from_radar(finite_arg(x_m, "x_m"), finite_arg(y_m, "y_m"), finite_arg(up_m, "up_m")));
      },
      py::arg("x_m"), py::arg("y_m"), py::arg("up_m") = 0.0,
      "scene position of a point x m east, y m north and up_m above the radar");
  g.def(
      "direction_from_heading",
      [](const geo::GeoReference& r, double heading_deg, double pitch_deg) {
        return to_numpy(r.direction_from_heading(finite_arg(heading_deg, "heading_deg"), finite_arg(pitch_deg, "pitch_deg")));
      },
      py::arg("heading_deg"), py::arg("pitch_deg") = 0.0,
      "unit scene direction of a heading (degrees clockwise from north) and pitch (degrees up)");
  g.def(
      "heading_deg",
      [](const geo::GeoReference& r, const py::handle& d) -> py::object {
        const double h = r.heading_deg(vec3_arg(d, "direction"));
        if (std::isnan(h)) return py::none();
        return py::float_(h);
      },
      py::arg("direction"), "heading in [0, 360) of a scene direction's horizontal part; None for a vertical one");

  m.def(
      "utm_from_lla",
      [](double lat_deg, double lon_deg) {
        const geo::UtmPosition u = geo::utm_from_lla(finite_arg(lat_deg, "lat_deg"), finite_arg(lon_deg, "lon_deg"));
        return py::make_tuple(zone_text(u), u.easting_m, u.northing_m);
      },
      py::arg("lat_deg"), py::arg("lon_deg"),
      "(zone, easting_m, northing_m) in the standard UTM zone ('32n'; UPS near the poles: 'n' / 's')");
  m.def(
      "lla_from_utm",
      [](const std::string& zone, double easting_m, double northing_m, double height_m) {
        geo::UtmPosition u{};
        geo::parse_utm_zone(zone, u.zone, u.north);
        u.easting_m = finite_arg(easting_m, "easting_m");
        u.northing_m = finite_arg(northing_m, "northing_m");
        return lla_tuple(geo::lla_from_utm(u, finite_arg(height_m, "height_m")));
      },
      py::arg("zone"), py::arg("easting_m"), py::arg("northing_m"), py::arg("height_m") = 0.0,
      "(lat_deg, lon_deg, height_m) of a UTM/UPS position");
}

}  // namespace beeview::python
