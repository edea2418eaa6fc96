// beeview.Renderer's Python bindings (the state and its locking: py_renderer.h).
#include "py_renderer.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace beeview::python {

void bind_renderer(py::module_& m) {
  py::class_<PyRenderer> c(m, "Renderer", "Renderer core (use beeview.Renderer, which adds keyword settings).");
  c.def(py::init([](std::optional<std::string> scene, std::optional<std::string> eye_path, py::object eye_directions,
                    std::optional<std::string> species, std::optional<std::string> georef, std::string axes,
                    std::string border, std::string profile, std::string effects, bool no_effects,
                    std::string skydome, bool no_skydome, std::string texture_filter, std::string acceptance_rule,
                    long demo_triangles, double eye_scale_m_per_mm, std::string gltf_camera, std::string dem, std::string ortho) {
          LoadArgs a;
          a.axes = axes;
          a.border = border;
          a.profile = profile;
          a.effects = effects;
          a.no_effects = no_effects;
          a.skydome = skydome;
          a.no_skydome = no_skydome;
          a.texture_filter = texture_filter;
          a.acceptance_rule = acceptance_rule;
          a.demo_triangles = demo_triangles;
          a.eye_scale_m_per_mm = eye_scale_m_per_mm;
          a.gltf_camera = gltf_camera;
          a.dem = dem;
          a.ortho = ortho;
          return std::make_unique<PyRenderer>(scene, eye_path, eye_directions, species, georef, a);
        }),
        py::arg("scene") = py::none(), py::arg("eye_path") = py::none(), py::arg("eye_directions") = py::none(),
        py::arg("species") = py::none(), py::arg("georef") = py::none(), py::arg("axes") = "y-up",
        py::arg("border") = "linear", py::arg("profile") = "clean", py::arg("effects") = "",
        py::arg("no_effects") = false, py::arg("skydome") = "", py::arg("no_skydome") = false,
        py::arg("texture_filter") = "", py::arg("acceptance_rule") = "", py::arg("demo_triangles") = render::kDefaultDemoTriangles,
        py::arg("eye_scale_m_per_mm") = 1e-3, py::arg("gltf_camera") = "", py::arg("dem") = "", py::arg("ortho") = "");
  c.def_property("mode", &PyRenderer::mode, &PyRenderer::set_mode, "'bee', 'panoramic' or 'pinhole'");
  c.def_property("position", &PyRenderer::position, &PyRenderer::set_position, "camera position x, y, z (scene metres)");
  c.def_property("direction", &PyRenderer::direction, &PyRenderer::set_direction,
                 "unit viewing direction (set: any non-zero length; keeps the up hint)");
  c.def_property("up", &PyRenderer::up, &PyRenderer::set_up,
                 "camera up axis (set: the up hint, the camera keeps its direction)");
  c.def("look_at", &PyRenderer::look_at, py::arg("target"), "look at a scene point (metres)");
  c.def("rotate_left", [](PyRenderer& r, double d) { r.turn(&render::Pose::yaw, d, 1, "degrees"); }, py::arg("degrees"),
        "turn left about the camera's up axis");
  c.def("rotate_right", [](PyRenderer& r, double d) { r.turn(&render::Pose::yaw, d, -1, "degrees"); }, py::arg("degrees"),
        "turn right about the camera's up axis");
  c.def("rotate_up", [](PyRenderer& r, double d) { r.turn(&render::Pose::pitch, d, 1, "degrees"); }, py::arg("degrees"),
        "look up about the camera's right axis");
  c.def("rotate_down", [](PyRenderer& r, double d) { r.turn(&render::Pose::pitch, d, -1, "degrees"); }, py::arg("degrees"),
        "look down about the camera's right axis");
  c.def("roll_right", [](PyRenderer& r, double d) { r.turn(&render::Pose::roll, d, 1, "degrees"); }, py::arg("degrees"),
        "roll clockwise (right side down) about the viewing direction");
  c.def("roll_left", [](PyRenderer& r, double d) { r.turn(&render::Pose::roll, d, -1, "degrees"); }, py::arg("degrees"),
        "roll anticlockwise (left side down) about the viewing direction");
  c.def("set_position_lla", &PyRenderer::set_position_lla, py::arg("lat_deg"), py::arg("lon_deg"), py::arg("height_m"),
        "camera at WGS84 latitude, longitude (degrees) and ellipsoidal height (metres)");
  c.def_property_readonly("position_lla", &PyRenderer::position_lla, "(lat_deg, lon_deg, height_m) of the camera");
  c.def("set_position_utm", &PyRenderer::set_position_utm, py::arg("zone"), py::arg("easting_m"), py::arg("northing_m"),
        py::arg("height_m"), "camera at a UTM/UPS position, zone like '32n'");
  c.def("set_position_crs", &PyRenderer::set_position_crs, py::arg("crs"), py::arg("x"), py::arg("y"),
        py::arg("height_m") = py::none(),
        "camera at x, y in any CRS PROJ knows (e.g. 'EPSG:25832'; easting/longitude first), height_m in its vertical "
        "datum, else ellipsoidal (None: 5 m above the ground)");
  c.def("set_position_radar", &PyRenderer::set_position_radar, py::arg("x_m"), py::arg("y_m"),
        py::arg("height_m") = py::none(),
        "camera x m east and y m north of the radar, height_m above it (None: 5 m above the ground)");
  c.def("place_above_ground", &PyRenderer::place_above_ground, py::arg("height_m"),
        "move the camera vertically to height_m (>= 0) above the ground below it");
  c.def_property_readonly("georef", &PyRenderer::georef_copy, "the scene's beeview.geo.GeoReference, or None");
  c.def_property("heading", &PyRenderer::heading, &PyRenderer::set_heading,
                 "viewing heading, degrees clockwise from north in [0, 360) (set: level view)");
  static const std::string quality_doc =
      "sampling preset: " + render::describe_quality_presets() + "; resets num_samples";
  c.def_property("quality", &PyRenderer::quality, &PyRenderer::set_quality, quality_doc.c_str());
  c.def_property("num_samples", &PyRenderer::num_samples, &PyRenderer::set_num_samples,
                 "rays per ommatidium requested (the sampler traces samples_traced)");
  c.def_property_readonly("samples_traced", &PyRenderer::samples_traced, "rays per ommatidium the sampler traces");
  c.def_property("sampler", &PyRenderer::sampler, &PyRenderer::set_sampler, "'disk', 'square' or 'vogel'");
  c.def_property("acceptance_angle", &PyRenderer::acceptance_angle, &PyRenderer::set_acceptance_angle,
                 "acceptance angle of every ommatidium, degrees in (0, 180); None if they differ");
  c.def_property("ommatidium_size", &PyRenderer::ommatidium_size, &PyRenderer::set_ommatidium_size,
                 "pixels per ommatidium in the bee image, [1, 64]");
  c.def_property(
      "pinhole_width", [](const PyRenderer& r) { return r.pinhole().width; },
      [](PyRenderer& r, int v) { r.set_camera(r.pinhole_, &render::PinholeCamera::width, v, "pinhole_width"); });
  c.def_property(
      "pinhole_height", [](const PyRenderer& r) { return r.pinhole().height; },
      [](PyRenderer& r, int v) { r.set_camera(r.pinhole_, &render::PinholeCamera::height, v, "pinhole_height"); });
  c.def_property(
      "pinhole_fov", [](const PyRenderer& r) { return r.pinhole().vfov_deg; },
      [](PyRenderer& r, double v) { r.set_camera(r.pinhole_, &render::PinholeCamera::vfov_deg, v, "pinhole_fov"); },
      "vertical field of view, degrees in (0, 180)");
  c.def_property(
      "panoramic_width", [](const PyRenderer& r) { return r.panoramic().width; },
      [](PyRenderer& r, int v) { r.set_camera(r.panoramic_, &render::PanoramicCamera::width, v, "panoramic_width"); });
  c.def_property_readonly("panoramic_height", [](const PyRenderer& r) { return r.panoramic().height(); });
  c.def_property(
      "panoramic_hfov", [](const PyRenderer& r) { return r.panoramic().hfov_deg; },
      [](PyRenderer& r, double v) { r.set_camera(r.panoramic_, &render::PanoramicCamera::hfov_deg, v, "panoramic_hfov"); },
      "horizontal span, degrees in (0, 360]");
  c.def_property(
      "panoramic_vfov", [](const PyRenderer& r) { return r.panoramic().vfov_deg; },
      [](PyRenderer& r, double v) { r.set_camera(r.panoramic_, &render::PanoramicCamera::vfov_deg, v, "panoramic_vfov"); },
      "vertical span, degrees in (0, 180]");
  c.def_property("background", &PyRenderer::background, &PyRenderer::set_background,
                 "colour of rays that hit nothing, r, g, b in [0, 1]");
  c.def_property("texture_filter", &PyRenderer::texture_filter, &PyRenderer::set_texture_filter,
                 "'bilinear', 'nearest' or 'filtered'");
  c.def("image_size", &PyRenderer::image_size, "(height, width) of the current mode's image");
  c.def("settings", &PyRenderer::settings, "every setting as a dict");
  c.def("scene_bounds", &PyRenderer::scene_bounds, "(min, max) corners of the scene's bounding box (metres)");
  c.def("measure_distance", &PyRenderer::measure_distance, py::arg("pos"), py::arg("dir"),
        "distance (m) from pos along dir to the first surface, or None");
  c.def("render", &PyRenderer::render, py::arg("dtype") = py::dtype::of<std::uint8_t>(),
        "image of the current mode, (H, W, 3) uint8 (or float32 in [0, 1])");
  c.def("render_agent", &PyRenderer::render_agent,
        "per-ommatidium colours of the bee eye: dict of eye, index, azimuth, elevation, color (N x 3 float32) and "
        "dir (N x 3 float64: unit viewing directions in the world frame for the current pose)");
  c.def("_time_agent_renders_cpp", &PyRenderer::time_agent_renders_cpp, py::arg("count"));
}

}  // namespace beeview::python
