// The C++ state behind beeview.Renderer: a scene, an eye, three cameras and
// their settings (bound to Python in py_renderer.cpp).
//
// Built with the command line's own set-up (the session library: scene, sidecars,
// effects, eye, sampler, default pose), so the same view gives the same
// pixels as `beeview render`.
//
// Threads: every access to the C++ state goes through locked(), which
// releases the GIL and then takes the renderer's mutex; so a call that waits
// for another thread's render never holds the GIL (the interpreter keeps
// running), and the GIL is never requested while the mutex is held (no
// deadlock). Python objects are built only outside locked().
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/geo/georeference.h"
#include "beeview/core/input_error.h"
#include "beeview/render/demo_scene.h"
#include "beeview/terrain/crs.h"
#include "beeview/render/image.h"
#include "beeview/render/quality.h"
#include "bindings.h"
#include "numpy_util.h"
#include "beeview/session/gltf_view.h"
#include "beeview/session/pose.h"
#include "beeview/session/view_setup.h"

namespace beeview::python {

enum class Mode { Bee, Panoramic, Pinhole };

inline Mode parse_mode(const std::string& s) {
  if (s == "bee") return Mode::Bee;
  if (s == "panoramic") return Mode::Panoramic;
  if (s == "pinhole") return Mode::Pinhole;
  throw py::value_error("mode: must be 'bee', 'panoramic' or 'pinhole', not '" + s + "'");
}
inline const char* mode_name(Mode m) { return m == Mode::Bee ? "bee" : m == Mode::Panoramic ? "panoramic" : "pinhole"; }

// The preset sample counts (render/quality.h), for the num_samples getter.
inline int preset_samples(const std::string& quality) { return render::quality_preset(quality).requested_samples; }

// "'fast', 'balanced' or 'accurate'": the accepted names, for messages.
inline std::string quoted_choices(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("'" + names[i] + "'");
  return out;
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What the constructor takes besides scene / eye / species / georef.
struct LoadArgs {
  std::string axes = "y-up", border = "linear", profile = "clean";
  std::string effects, skydome, texture_filter, acceptance_rule;
  std::string dem, ortho;  // a field site from rasters ("" = none)
  bool no_effects = false, no_skydome = false;
  long demo_triangles = render::kDefaultDemoTriangles;
  double eye_scale_m_per_mm = 1e-3;
  std::string gltf_camera;  // "": none
};

class PyRenderer {
 public:
  PyRenderer(std::optional<std::string> scene, std::optional<std::string> eye_path, const py::object& eye_directions,
             std::optional<std::string> species, std::optional<std::string> georef, const LoadArgs& a) {
    session::ViewOptions& o = opts_;
    if (scene && !scene->empty()) o.scene = scene;  // "" as None: the demo terrain
    if (!a.dem.empty()) o.dem = a.dem;
    if (!a.ortho.empty()) o.ortho = a.ortho;
    session::check_view_options(o, nullptr);  // dem with scene, ortho without dem: OptionError
    if (a.demo_triangles < render::kMinDemoTriangles || a.demo_triangles > render::kMaxDemoTriangles)
      throw py::value_error("demo_triangles: " + demo_triangles_range());
    o.demo_triangles = a.demo_triangles;
    if (a.axes != "y-up" && a.axes != "z-up" && a.axes != "left-handed")
      throw py::value_error("axes: must be 'y-up', 'z-up' or 'left-handed', not '" + a.axes + "'");
    o.axes = a.axes;
    eye::parse_border_method(a.border);  // InputError for an unknown name
    o.eye.border = a.border;
    if (a.profile != "clean" && a.profile != "thesis")
      throw py::value_error("profile: must be 'clean' or 'thesis', not '" + a.profile + "'");
    o.eye.profile = a.profile;
    if (species && !species->empty()) o.eye.species_file = species;
    if (georef && !georef->empty()) o.georef_file = georef;
    if (!a.effects.empty()) o.effects_file = a.effects;
    o.no_effects = a.no_effects;
    if (!a.skydome.empty()) o.skydome = a.skydome;
    o.no_skydome = a.no_skydome;
    if (!a.texture_filter.empty()) render::parse_texture_filter(a.texture_filter);
    if (!a.texture_filter.empty()) o.texture_filter = a.texture_filter;
    if (!a.acceptance_rule.empty() && a.acceptance_rule != "constant" && a.acceptance_rule != "local")
      throw py::value_error("acceptance_rule: must be 'constant' or 'local', not '" + a.acceptance_rule + "'");
    if (!a.acceptance_rule.empty()) o.acceptance_rule = a.acceptance_rule;
    if (!std::isfinite(a.eye_scale_m_per_mm) || !(a.eye_scale_m_per_mm > 0))
      throw py::value_error("eye_scale_m_per_mm: must be a finite number > 0");
    o.eye_scale_m_per_mm = a.eye_scale_m_per_mm;
    if (eye_path && !eye_path->empty()) (ends_with(*eye_path, ".eye") ? o.eye_file : o.eye_csv) = *eye_path;
    if (!eye_directions.is_none()) {
      for (const auto& p : pairs_arg(eye_directions, "eye")) o.eye_directions.push_back({p[0], p[1]});
      if (o.eye_directions.empty()) throw py::value_error("eye: the array has no rows");
    }
    if (!a.gltf_camera.empty()) o.gltf_camera = a.gltf_camera;
    sampler_ = std::make_unique<render::Sampler>(session::make_sampler(o));
    {
      py::gil_scoped_release nogil;  // loading takes seconds: let other threads run
      if (o.gltf_camera) {
        // The file's camera gives the mode, the pose and (a compound eye) the eye (docs/gltf.md).
        scene_ = session::load_scene(o, stderr_messages());
        session::GltfView v = session::make_gltf_view(o, scene_, 0, 0);
        mode_ = v.kind == session::GltfView::Kind::Bee         ? Mode::Bee
                : v.kind == session::GltfView::Kind::Panoramic ? Mode::Panoramic
                                                               : Mode::Pinhole;
        pose_ = v.pose;
        pinhole_ = v.pinhole;
        panoramic_ = v.panoramic;
        eye_ = std::make_unique<render::CompoundEye>(v.eye ? std::move(*v.eye) : session::make_eye(opts_));
        for (const std::string& n : v.notes) stderr_messages()("note: " + n);
      } else {
      eye_ = std::make_unique<render::CompoundEye>(session::make_eye(o));
      scene_ = session::load_scene(o, stderr_messages());
      try {
        pose_ = session::make_pose(o, *scene_.scene, scene_.georef.get());
      } catch (const InputError& e) {
        // No ground below the scene's centre (e.g. a vertical canvas): start
        // at the centre of its bounding box instead; set the position.
        if (e.field() != "--height-above-ground" && e.field() != "--scene") throw;
        pose_ = render::Pose();
        pose_.set_position((scene_.scene->bounds_min() + scene_.scene->bounds_max()) / 2);
      }
      }
    }
    renderer_ = std::make_unique<render::Renderer>(*scene_.scene);
    session::configure_renderer(*renderer_, scene_);
    renderer_->set_background(background_);
    up_hint_ = session::scene_up(scene_.georef.get());
  }

  // Runs f on the C++ state: GIL released, mutex held (see the file comment).
  // f must not touch Python objects.
  template <class F>
  void locked(F&& f) const {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    f();
  }
  // A copy of some C++ state, taken under locked().
  template <class F>
  auto snapshot(F&& f) const {
    decltype(f()) value{};
    locked([&] { value = f(); });
    return value;
  }

  // --- mode and pose -------------------------------------------------------
  std::string mode() const { return mode_name(snapshot([&] { return mode_; })); }
  void set_mode(const std::string& m) {
    const Mode parsed = parse_mode(m);
    locked([&] { mode_ = parsed; });
  }
  py::array_t<double> position() const { return to_numpy(snapshot([&] { return pose_.position(); })); }
  void set_position(const py::handle& p) {
    const Eigen::Vector3d v = vec3_arg(p, "position");
    locked([&] { pose_.set_position(v); });
  }
  py::array_t<double> direction() const { return to_numpy(snapshot([&] { return Eigen::Vector3d(pose_.forward()); })); }
  void set_direction(const py::handle& d) {
    const Eigen::Vector3d v = vec3_arg(d, "direction");
    if (v.cwiseAbs().maxCoeff() == 0) throw py::value_error("direction: must not be the zero vector");
    locked([&] { pose_.set_direction(v, up_hint_); });
  }
  py::array_t<double> up() const { return to_numpy(snapshot([&] { return Eigen::Vector3d(pose_.up()); })); }
  py::array_t<double> up_hint() const { return to_numpy(snapshot([&] { return up_hint_; })); }
  void set_up(const py::handle& u) {
    const Eigen::Vector3d v = vec3_arg(u, "up");
    if (v.cwiseAbs().maxCoeff() == 0) throw py::value_error("up: must not be the zero vector");
    locked([&] {
      up_hint_ = render::unit_vector(v);
      pose_.set_direction(pose_.forward(), up_hint_);
    });
  }
  void look_at(const py::handle& target) {
    const Eigen::Vector3d t = vec3_arg(target, "target");
    bool same = false;
    locked([&] {
      same = (t - pose_.position()).cwiseAbs().maxCoeff() == 0;
      if (!same) pose_.look_at(t, up_hint_);
    });
    if (same) throw py::value_error("look_at: the target is the camera position");
  }
  void turn(void (render::Pose::*axis)(double), double degrees, double sign, const char* name) {
    finite_arg(degrees, name);
    locked([&] { (pose_.*axis)(sign * degrees); });
  }

  // --- geo -----------------------------------------------------------------
  // The georeference never changes after construction: no lock needed.
  const geo::GeoReference& georef(const char* what) const {
    if (!scene_.georef)
      throw py::value_error(std::string(what) + ": needs a georeferenced scene (<scene>.georef.json or georef=)");
    return *scene_.georef;
  }
  std::optional<geo::GeoReference> georef_copy() const {
    if (!scene_.georef) return std::nullopt;
    const geo::GeoReference& g = *scene_.georef;
    return geo::GeoReference(g.origin(), g.scene_to_enu(), g.radar());
  }
  void set_position_lla(double lat_deg, double lon_deg, double height_m) {
    const geo::GeoReference& g = georef("set_position_lla");
    // Named after this method's arguments, not the library's fields.
    if (!std::isfinite(lat_deg) || lat_deg < -90 || lat_deg > 90)
      throw py::value_error("set_position_lla: lat_deg must be a finite latitude in [-90, 90], got " + py::str(py::float_(lat_deg)).cast<std::string>());
    if (!std::isfinite(lon_deg) || lon_deg < -180 || lon_deg > 180)
      throw py::value_error("set_position_lla: lon_deg must be a finite longitude in [-180, 180], got " +
                            py::str(py::float_(lon_deg)).cast<std::string>());
    finite_arg(height_m, "set_position_lla: height_m");
    const Eigen::Vector3d p = g.scene_from_lla({lat_deg, lon_deg, height_m});
    locked([&] { pose_.set_position(p); });
  }
  py::tuple position_lla() const {
    const geo::GeoReference& g = georef("position_lla");
    const geo::LatLonHeight p = g.lla_from_scene(snapshot([&] { return pose_.position(); }));
    return py::make_tuple(p.lat_deg, p.lon_deg, p.height_m);
  }
  void set_position_utm(const std::string& zone, double easting_m, double northing_m, double height_m) {
    const geo::GeoReference& g = georef("set_position_utm");
    geo::UtmPosition u{};
    geo::parse_utm_zone(zone, u.zone, u.north);
    u.easting_m = finite_arg(easting_m, "easting_m");
    u.northing_m = finite_arg(northing_m, "northing_m");
    const Eigen::Vector3d p = g.scene_from_lla(geo::lla_from_utm(u, finite_arg(height_m, "height_m")));
    locked([&] { pose_.set_position(p); });
  }
  void set_position_crs(const std::string& crs, double x, double y, std::optional<double> height_m) {
    const geo::GeoReference& g = georef("set_position_crs");
    const terrain::Crs c = terrain::Crs::from_user_input(crs, "", "set_position_crs: crs");
    const geo::LatLonHeight lla = terrain::lla_from_crs(c, finite_arg(x, "x"), finite_arg(y, "y"),
                                                        height_m ? finite_arg(*height_m, "height_m") : 0.0, "",
                                                        "set_position_crs");
    Eigen::Vector3d p = g.scene_from_lla(lla);
    // Without a height: 5 m above the ground, as `beeview render --at-crs CRS,X,Y`.
    if (!height_m) p = session::above_ground(*scene_.scene, scene_.georef.get(), p, 5.0, "set_position_crs");
    locked([&] { pose_.set_position(p); });
  }
  void set_position_radar(double x_m, double y_m, std::optional<double> height_m) {
    const geo::GeoReference& g = georef("set_position_radar");
    if (!g.radar()) throw py::value_error("set_position_radar: the georeference has no radar position");
    Eigen::Vector3d p = g.scene_from_radar(finite_arg(x_m, "x_m"), finite_arg(y_m, "y_m"),
                                           height_m ? finite_arg(*height_m, "height_m") : 0.0);
    // Without a height: 5 m above the ground, as `beeview render --at-radar x,y`
    // (the scene itself is never modified: no lock needed for the ray).
    if (!height_m) p = session::above_ground(*scene_.scene, scene_.georef.get(), p, 5.0, "set_position_radar");
    locked([&] { pose_.set_position(p); });
  }
  void place_above_ground(double height_m) {
    finite_arg(height_m, "place_above_ground: height_m");
    const Eigen::Vector3d here = snapshot([&] { return pose_.position(); });
    const Eigen::Vector3d p =
        session::above_ground(*scene_.scene, scene_.georef.get(), here, height_m, "place_above_ground(height_m)");
    locked([&] { pose_.set_position(p); });
  }
  double heading() const {
    const geo::GeoReference& g = georef("heading");
    const double h = g.heading_deg(snapshot([&] { return Eigen::Vector3d(pose_.forward()); }));
    if (std::isnan(h)) throw py::value_error("heading: the camera looks straight up or down");
    return h;
  }
  void set_heading(double heading_deg) {
    const geo::GeoReference& g = georef("heading");
    const Eigen::Vector3d d = g.direction_from_heading(finite_arg(heading_deg, "heading"));
    locked([&] { pose_.set_direction(d, g.up()); });
  }

  // --- settings ------------------------------------------------------------
  std::string quality() const { return snapshot([&] { return opts_.quality; }); }
  void set_quality(const std::string& q) {
    const std::vector<std::string> names = render::quality_names();
    if (std::find(names.begin(), names.end(), q) == names.end())
      throw py::value_error("quality: must be " + quoted_choices(names) + ", not '" + q + "'");
    rebuild_sampler([&](session::ViewOptions& o) {
      o.quality = q;
      o.samples.reset();  // the preset's count
    });
  }
  int num_samples() const {
    return snapshot([&] { return opts_.samples.value_or(preset_samples(opts_.quality)); });
  }
  void set_num_samples(int n) {
    if (n < 1 || n > 100'000) throw py::value_error("num_samples: must be in [1, 100000]");
    rebuild_sampler([&](session::ViewOptions& o) { o.samples = n; });
  }
  std::string sampler() const { return render::to_string(snapshot([&] { return sampler_->kind(); })); }
  void set_sampler(const std::string& kind) {
    if (kind != "disk" && kind != "square" && kind != "vogel")
      throw py::value_error("sampler: must be 'disk', 'square' or 'vogel', not '" + kind + "'");
    rebuild_sampler([&](session::ViewOptions& o) { o.sampler = kind; });
  }
  int samples_traced() const { return snapshot([&] { return sampler_->sample_count(); }); }
  // The common acceptance angle, or None when the ommatidia differ (local rule, .eye files).
  std::optional<double> acceptance_angle() const {
    return snapshot([&]() -> std::optional<double> {
      const double a0 = eye_->ommatidia(0).front().acceptance_deg;
      for (int e = 0; e < 2; ++e)
        for (const auto& om : eye_->ommatidia(e))
          if (om.acceptance_deg != a0) return std::nullopt;
      return a0;
    });
  }
  void set_acceptance_angle(double deg) {
    if (!std::isfinite(deg) || !(deg > 0) || !(deg < 180))
      throw py::value_error("acceptance_angle: must be in (0, 180) degrees");
    locked([&] {
      eye_->set_acceptance_deg(deg);
      opts_.acceptance_deg = deg;
    });
  }
  int ommatidium_size() const { return snapshot([&] { return ommatidium_px_; }); }
  void set_ommatidium_size(int s) {
    if (s < 1 || s > 64) throw py::value_error("ommatidium_size: must be in [1, 64] pixels");
    locked([&] { ommatidium_px_ = s; });
  }
  render::PinholeCamera pinhole() const { return snapshot([&] { return pinhole_; }); }
  render::PanoramicCamera panoramic() const { return snapshot([&] { return panoramic_; }); }
  template <class Camera, class Value>
  void set_camera(Camera& camera, Value Camera::*field, Value v, const char* name) {
    Camera c = snapshot([&] { return camera; });
    c.*field = v;
    try {
      c.validate();
    } catch (const InputError& e) {
      throw py::value_error(std::string(name) + ": " + e.reason());
    }
    locked([&] { camera.*field = v; });
  }
  py::tuple background() const {
    const render::Rgb c = snapshot([&] { return background_; });
    return py::make_tuple(c.r, c.g, c.b);
  }
  void set_background(const py::handle& c) {
    const Eigen::Vector3d v = vec3_arg(c, "background");
    if (v.minCoeff() < 0 || v.maxCoeff() > 1) throw py::value_error("background: components must be in [0, 1]");
    locked([&] {
      background_ = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
      renderer_->set_background(background_);
    });
  }
  std::string texture_filter() const { return render::to_string(snapshot([&] { return scene_.scene->filter(); })); }
  void set_texture_filter(const std::string& f) {
    render::TextureFilter parsed;
    try {
      parsed = render::parse_texture_filter(f);
    } catch (const std::exception& e) {
      throw py::value_error(std::string("texture_filter: ") + e.what());
    }
    locked([&] { scene_.scene->set_filter(parsed); });
  }

  // (height, width) of the current mode's image.
  py::tuple image_size() const {
    std::pair<int, int> hw;
    locked([&] {
      if (mode_ == Mode::Pinhole)
        hw = {pinhole_.height, pinhole_.width};
      else if (mode_ == Mode::Panoramic)
        hw = {panoramic_.height(), panoramic_.width};
      else
        hw = {eye_->image_height(ommatidium_px_), eye_->image_width(ommatidium_px_)};
    });
    return py::make_tuple(hw.first, hw.second);
  }

  py::dict settings() const {
    const render::PinholeCamera pin = pinhole();
    const render::PanoramicCamera pano = panoramic();
    const int s = ommatidium_size();
    py::dict d;
    d["mode"] = mode();
    d["position"] = position();
    d["direction"] = direction();
    d["up"] = up();
    d["up_hint"] = up_hint();
    d["quality"] = quality();
    d["num_samples"] = num_samples();
    d["samples_traced"] = samples_traced();
    d["sampler"] = sampler();
    d["acceptance_angle"] = acceptance_angle();
    d["ommatidium_size"] = s;
    d["ommatidia"] = eye_->size();  // the eye's layout never changes after construction
    d["bee_width"] = eye_->image_width(s);
    d["bee_height"] = eye_->image_height(s);
    d["pinhole_width"] = pin.width;
    d["pinhole_height"] = pin.height;
    d["pinhole_fov"] = pin.vfov_deg;
    d["panoramic_width"] = pano.width;
    d["panoramic_height"] = pano.height();
    d["panoramic_hfov"] = pano.hfov_deg;
    d["panoramic_vfov"] = pano.vfov_deg;
    d["background"] = background();
    d["texture_filter"] = texture_filter();
    d["scene"] = scene_.path;
    d["georeferenced"] = static_cast<bool>(scene_.georef);
    d["effects_file"] = scene_.effects_source;
    d["kernel"] = renderer_->kernel_name();
    return d;
  }

  py::tuple scene_bounds() const {
    return py::make_tuple(to_numpy(scene_.scene->bounds_min()), to_numpy(scene_.scene->bounds_max()));
  }

  // The scene is never modified after construction (the texture filter is
  // set under the lock, and distance queries do not read textures).
  std::optional<double> measure_distance(const py::handle& pos, const py::handle& dir) const {
    const Eigen::Vector3d p = vec3_arg(pos, "pos"), d = vec3_arg(dir, "dir");
    if (d.cwiseAbs().maxCoeff() == 0) throw py::value_error("dir: must not be the zero vector");
    py::gil_scoped_release nogil;
    return renderer_->measure_distance(p, d);
  }

  // --- rendering -----------------------------------------------------------
  py::array render(const py::object& dtype) {
    const py::dtype want = py::dtype::from_args(dtype);
    const bool as_float = want.is(py::dtype::of<float>());
    if (!as_float && !want.is(py::dtype::of<std::uint8_t>()))
      throw py::value_error("dtype: must be numpy.uint8 or numpy.float32");
    render::Image image;
    locked([&] {
      if (mode_ == Mode::Pinhole)
        image = renderer_->render(pinhole_, pose_);
      else if (mode_ == Mode::Panoramic)
        image = renderer_->render(panoramic_, pose_);
      else
        image = eye_->paint(renderer_->render(*eye_, *sampler_, pose_), ommatidium_px_);
    });
    if (as_float) return image_float32(std::move(image));
    return image_uint8(image);
  }

  // Per-ommatidium colours of the bee eye (whatever the mode): left eye, then
  // right; with each ommatidium's world-frame viewing direction for the pose rendered.
  py::dict render_agent() {
    std::vector<render::Rgb> colours;
    std::vector<double> dirs;
    locked([&] {
      colours = renderer_->render(*eye_, *sampler_, pose_);
      dirs = render::agent_directions(*eye_, pose_);
    });
    if (!agent_built_) build_agent_arrays();
    py::dict d;
    d["eye"] = agent_eye_;
    d["index"] = agent_index_;
    d["azimuth"] = agent_azimuth_;
    d["elevation"] = agent_elevation_;
    d["color"] = adopt_colours(std::move(colours));
    const auto n = static_cast<py::ssize_t>(dirs.size() / 3);
    d["dir"] = adopt(std::move(dirs), {n, 3});
    return d;
  }

  // Seconds for `count` bee-eye renders in C++ alone (no Python between them),
  // each with the world-frame directions render_agent gives: the baseline of
  // the Python overhead benchmark (bench/python_agent_overhead.py).
  double time_agent_renders_cpp(int count) {
    if (count < 1) throw py::value_error("count: must be at least 1");
    double seconds = 0;
    locked([&] {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < count; ++i) {
        std::vector<render::Rgb> colours = renderer_->render(*eye_, *sampler_, pose_);
        const std::vector<double> dirs = render::agent_directions(*eye_, pose_);
        if (colours.size() != eye_->size() || dirs.size() != 3 * eye_->size())
          throw std::logic_error("one colour and direction per ommatidium expected");
      }
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
    return seconds;
  }

  render::PinholeCamera pinhole_;
  render::PanoramicCamera panoramic_;

 private:
  // Applies `change` to a copy of the options, builds the sampler they
  // describe (may throw: then nothing changes), then swaps both in.
  template <class F>
  void rebuild_sampler(F&& change) {
    session::ViewOptions o = snapshot([&] { return opts_; });
    change(o);
    auto s = std::make_unique<render::Sampler>(session::make_sampler(o));
    locked([&] {
      sampler_ = std::move(s);
      opts_.quality = o.quality;
      opts_.samples = o.samples;
      opts_.sampler = o.sampler;
    });
  }
  // The agent output's constant columns (the eye never changes; GIL held).
  void build_agent_arrays() {
    const std::size_t n = eye_->size();
    std::vector<std::uint8_t> which(n);
    std::vector<std::int32_t> index(n);
    std::vector<double> az(n), el(n);
    std::size_t k = 0;
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye_->ommatidia(e).size(); ++i, ++k) {
        which[k] = static_cast<std::uint8_t>(e);
        index[k] = static_cast<std::int32_t>(i);
        az[k] = render::agent_azimuth_deg(eye_->ommatidia(e)[i].azimuth_deg);
        el[k] = eye_->ommatidia(e)[i].elevation_deg;
      }
    const auto len = static_cast<py::ssize_t>(n);
    agent_eye_ = read_only(adopt(std::move(which), {len}));
    agent_index_ = read_only(adopt(std::move(index), {len}));
    agent_azimuth_ = read_only(adopt(std::move(az), {len}));
    agent_elevation_ = read_only(adopt(std::move(el), {len}));
    agent_built_ = true;
  }

  session::ViewOptions opts_;
  session::LoadedScene scene_;
  std::unique_ptr<render::CompoundEye> eye_;
  std::unique_ptr<render::Sampler> sampler_;
  std::unique_ptr<render::Renderer> renderer_;
  render::Pose pose_;
  Eigen::Vector3d up_hint_{0, 1, 0};
  Mode mode_ = Mode::Bee;
  int ommatidium_px_ = 4;
  render::Rgb background_ = session::kDefaultBackground;  // `beeview render`'s default
  mutable std::mutex mutex_;
  bool agent_built_ = false;
  py::array agent_eye_, agent_index_, agent_azimuth_, agent_elevation_;
};

}  // namespace beeview::python
