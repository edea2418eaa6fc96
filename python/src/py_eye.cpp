// beeview.eye: the zone routine, species files and eye borders from Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "beeview/eyemodel/border.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/species.h"
#include "beeview/eyemodel/zone_routine.h"
#include "bindings.h"
#include "beeview/session/eye_options.h"
#include "numpy_util.h"

namespace beeview::python {
namespace {

session::EyeOptions eye_options(const std::optional<std::string>& species, const std::optional<std::string>& border_table,
                            const std::string& border, const std::string& profile,
                            const std::optional<std::string>& zone3_factor) {
  session::EyeOptions o;
  if (species && !species->empty()) o.species_file = species;  // "" as None
  if (border_table && !border_table->empty()) o.border_table = border_table;
  eye::parse_border_method(border);  // InputError naming the accepted names
  o.border = border;
  if (profile != "clean" && profile != "thesis")
    throw py::value_error("profile: must be 'clean' or 'thesis', not '" + profile + "'");
  o.profile = profile;
  if (zone3_factor) eye::parse_zone3_factor(*zone3_factor);
  if (zone3_factor && !zone3_factor->empty()) o.zone3_factor = zone3_factor;
  return o;
}

py::array_t<double> table_array(const eye::BorderTable& t) {
  std::vector<double> v;
  for (const auto& p : t.points) {
    v.push_back(p.elevation_deg);
    v.push_back(p.azimuth_deg);
  }
  return adopt(std::move(v), {static_cast<py::ssize_t>(t.points.size()), 2});
}

py::array_t<double> directions_array(const std::vector<eye::Direction>& dirs) {
  std::vector<double> v;
  v.reserve(2 * dirs.size());
  for (const auto& d : dirs) {
    v.push_back(d.azimuth_deg);
    v.push_back(d.elevation_deg);
  }
  return adopt(std::move(v), {static_cast<py::ssize_t>(dirs.size()), 2});
}

}  // namespace

void bind_eye(py::module_& m) {
  m.def(
      "generate",
      [](std::optional<std::string> species, std::string border, std::string profile,
         std::optional<std::string> border_table, std::optional<std::string> zone3_factor, bool with_zones) -> py::object {
        const session::EyeOptions o = eye_options(species, border_table, border, profile, zone3_factor);
        eye::Eye e;
        {
          py::gil_scoped_release nogil;  // the fitted border runs Ceres (about a second)
          e = session::generate(o, session::load_species(o));
        }
        std::vector<double> v;
        v.reserve(2 * e.ommatidia.size());
        for (const auto& om : e.ommatidia) {
          v.push_back(om.azimuth_deg);
          v.push_back(om.elevation_deg);
        }
        py::array_t<double> dirs = adopt(std::move(v), {static_cast<py::ssize_t>(e.ommatidia.size()), 2});
        if (!with_zones) return std::move(dirs);
        std::vector<std::int32_t> zone, row;
        for (const auto& om : e.ommatidia) {
          zone.push_back(om.zone);
          row.push_back(om.row);
        }
        py::dict d;
        const auto n = static_cast<py::ssize_t>(e.ommatidia.size());
        d["directions"] = dirs;
        d["zone"] = adopt(std::move(zone), {n});
        d["row"] = adopt(std::move(row), {n});
        return std::move(d);
      },
      py::arg("species") = py::none(), py::arg("border") = "linear", py::arg("profile") = "clean",
      py::arg("border_table") = py::none(), py::arg("zone3_factor") = py::none(), py::arg("with_zones") = false,
      "Ommatidia of the right eye by the zone routine: (N, 2) float64 array of azimuth_deg, elevation_deg "
      "(with_zones: a dict that adds each ommatidium's zone 1..4 and signed row). species: JSON file "
      "(None: the built-in honeybee); border: 'linear', 'fritsch-carlson' or 'fitted'; profile: 'clean' or 'thesis'.");

  m.def(
      "load_species",
      [](std::optional<std::string> path, std::optional<std::string> border_table) {
        session::EyeOptions o;
        if (path && !path->empty()) o.species_file = path;
        if (border_table && !border_table->empty()) o.border_table = border_table;
        const eye::Species s = session::load_species(o);
        py::dict d;
        d["name"] = s.name;
        d["source"] = s.source;
        d["h_min_deg"] = s.angles.h_min_deg;
        d["h_mid_deg"] = s.angles.h_mid_deg;
        d["h_max_deg"] = s.angles.h_max_deg;
        d["v_min_deg"] = s.angles.v_min_deg;
        d["v_max_deg"] = s.angles.v_max_deg;
        d["pole_guard_deg"] = s.pole_guard_deg;
        d["acceptance_deg"] = s.acceptance_deg;
        d["lateral"] = table_array(s.lateral);
        d["frontal"] = table_array(s.frontal);
        d["lateral_outside_deg"] = s.lateral_outside_deg;
        d["frontal_outside_deg"] = s.frontal_outside_deg;
        return d;
      },
      py::arg("path") = py::none(), py::arg("border_table") = py::none(),
      "A species file's constants as a dict (None: the built-in honeybee); the border tables are (N, 2) "
      "arrays of elevation_deg, azimuth_deg. Validated: bad files raise InputError naming the field.");

  m.def(
      "border",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& elevation_deg, std::string side, std::string method,
         std::optional<std::string> species, std::optional<std::string> border_table) {
        if (side != "lateral" && side != "frontal")
          throw py::value_error("side: must be 'lateral' or 'frontal', not '" + side + "'");
        const session::EyeOptions o = eye_options(species, border_table, method, "clean", std::nullopt);
        const eye::Species s = session::load_species(o);
        const bool lateral = side == "lateral";
        std::unique_ptr<eye::BorderFunction> f;
        {
          py::gil_scoped_release nogil;
          f = eye::make_border(lateral ? s.lateral : s.frontal, eye::parse_border_method(method),
                               lateral ? s.lateral_outside_deg : s.frontal_outside_deg);
        }
        py::array_t<double> out(std::vector<py::ssize_t>(elevation_deg.shape(), elevation_deg.shape() + elevation_deg.ndim()));
        const double* src = elevation_deg.data();
        double* dst = out.mutable_data();
        for (py::ssize_t i = 0; i < elevation_deg.size(); ++i) {
          if (!std::isfinite(src[i])) throw py::value_error("elevation_deg: element " + std::to_string(i) + " is not finite");
          dst[i] = f->azimuth_deg(src[i]);
        }
        return out;
      },
      py::arg("elevation_deg"), py::arg("side") = "lateral", py::arg("method") = "linear",
      py::arg("species") = py::none(), py::arg("border_table") = py::none(),
      "Azimuth (degrees) of the eye border at each elevation (degrees): the lateral (zones 1/2) or frontal "
      "(zones 3/4) side, interpolated 'linear', 'fritsch-carlson' or 'fitted' (Ceres).");

  m.def(
      "load_ommatidia",
      [](const std::string& path) { return directions_array(eye::load_ommatidia_csv(path)); }, py::arg("path"),
      "An ommatidia CSV (azimuth, elevation per ommatidium) as an (N, 2) float64 array.");
}

}  // namespace beeview::python
