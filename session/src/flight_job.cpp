#include "beeview/session/flight_job.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "beeview/core/angles.h"
#include "beeview/core/atomic_file.h"
#include "beeview/geo/track.h"
#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "beeview/session/fingerprint.h"
#include "beeview/session/pose.h"

namespace beeview::session {
namespace {
namespace fs = std::filesystem;

std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06zu.png", k);
  return buf;
}

geo::FlightPath flight_path(const FlightSpec& spec, const geo::GeoReference* georef) {
  const auto fixes = geo::parse_track_csv(spec.track_text, spec.track_label, geo::parse_track_format(spec.format), georef);
  const Eigen::Vector3d up = scene_up(georef);
  const Eigen::Vector3d north = georef ? georef->direction_from_heading(0) : Eigen::Vector3d(0, 0, -1);
  return geo::FlightPath(fixes, up, north);
}

// The effects as the sidecar records them: every number that changes a frame.
nlohmann::json effects_json(const render::Effects& e) {
  nlohmann::json j = {{"skydome", e.skydome}};
  if (e.sun) {
    const Eigen::Vector3d d = e.sun->direction.normalized();
    j["sun"] = {{"direction", {d.x(), d.y(), d.z()}}, {"ambient", e.sun->ambient}, {"shadows", e.sun->shadows}};
  }
  if (e.haze)
    j["haze"] = {{"distance_m", e.haze->distance_m},
                 {"colour", {e.haze->colour.r, e.haze->colour.g, e.haze->colour.b}}};
  return j;
}

}  // namespace

// Every frame's pose, for the sidecar.
static nlohmann::json frames_json(const std::vector<geo::PathPoint>& points, const geo::GeoReference* georef) {
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    nlohmann::json f = {{"index", k},
                        {"file", "frames/" + frame_name(k)},
                        {"time_s", p.time_s},
                        {"scene_m", {p.scene_m.x(), p.scene_m.y(), p.scene_m.z()}},
                        {"heading_deg", p.heading_deg}};
    if (georef) {
      const auto lla = georef->lla_from_scene(p.scene_m);
      f["lat_deg"] = lla.lat_deg, f["lon_deg"] = lla.lon_deg, f["height_m"] = lla.height_m;
    }
    frames.push_back(f);
  }
  return frames;
}

std::size_t count_flight_frames(const FlightSpec& spec, const geo::GeoReference* georef) {
  return flight_path(spec, georef).frame_times(spec.fps).size();
}

FlightJob::FlightJob(FlightSpec spec, const LoadedScene& scene, const render::CompoundEye& eye,
                     const render::Sampler& sampler, const ViewOptions& view, Access access)
    : spec_(std::move(spec)), eye_(eye), sampler_(sampler) {
  if (spec_.ommatidium_px < 1 || spec_.ommatidium_px > 64) throw InputError("", 0, "ommatidium_px", "must be in [1, 64]");
  const geo::GeoReference* georef = scene.georef.get();
  const geo::FlightPath path = flight_path(spec_, georef);
  const Eigen::Vector3d up = scene_up(georef);
  const Eigen::Vector3d north = georef ? georef->direction_from_heading(0) : Eigen::Vector3d(0, 0, -1);
  const std::vector<double> times = path.frame_times(spec_.fps);

  // Each frame above the ground below it (the last ground seen where a ray misses).
  std::vector<geo::PathPoint> points;
  double last_ground = scene.scene->bounds_min().dot(up);
  std::size_t groundless = 0, first_groundless = 0, last_groundless = 0;
  for (geo::PathPoint p : path.poses(times)) {
    Eigen::Vector3d pos = p.scene_m;
    if (!p.has_height) {
      const Eigen::Vector3d above = pos - pos.dot(up) * up + (highest_along(*scene.scene, up) + 10) * up;
      const auto d = scene.scene->distance(above, -up);
      if (d) {
        last_ground = above.dot(up) - *d;
      } else {
        if (!groundless++) first_groundless = poses_.size();
        last_groundless = poses_.size();
      }
      pos = pos - pos.dot(up) * up + (last_ground + spec_.height_above_ground_m) * up;
    }
    p.scene_m = pos;
    render::Pose pose;
    pose.set_position(pos);
    const double a = p.heading_deg * kPi / 180;
    const Eigen::Vector3d east = north.cross(up);
    pose.set_direction(std::cos(a) * north + std::sin(a) * east, up);
    // A fixed head turn relative to the flight direction (--yaw/--pitch/--roll).
    pose.yaw(view.yaw_deg);
    pose.pitch(view.pitch_deg);
    pose.roll(view.roll_deg);
    points.push_back(p);
    poses_.push_back(pose);
  }
  if (groundless) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%zu of %zu frames (the first at t = %.2f s, the last at t = %.2f s) have no ground below them: "
                  "outside the scene%s or over holes in it; they are flown at --height-above-ground above the last "
                  "ground seen",
                  groundless, poses_.size(), times[first_groundless], times[last_groundless],
                  scene.terrain ? " (the DEM)" : "");
    notes_.push_back(buf);
  }
  width_ = eye_.image_width(spec_.ommatidium_px);
  height_ = eye_.image_height(spec_.ommatidium_px);

  sidecar_ = {
      {"beeview", "0.1.0"},
      {"track", spec_.track_label},
      {"track_format", spec_.format},
      {"track_fnv1a64", fnv1a64_hex(spec_.track_text)},
      {"scene", scene.path},
      {"ortho", scene.terrain && scene.terrain->ortho ? scene.terrain->ortho->path : ""},
      {"scene_triangles", scene.scene->triangle_count()},
      {"axes", view.axes},
      {"texture_filter", render::to_string(scene.scene->filter())},
      {"effects", effects_json(scene.effects)},
      {"fps", spec_.fps},
      {"frame_count", points.size()},
      {"height_above_ground_m", spec_.height_above_ground_m},
      {"samples", sampler_.sample_count()},
      {"sampler", render::to_string(sampler_.kind())},
      {"ommatidia", eye_.size()},
      {"eye_fnv1a64", eye_checksum(eye_)},
      {"eye_file", view.eye_file.value_or("")},
      {"eye_csv", view.eye_csv.value_or("")},
      {"ommatidium_px", spec_.ommatidium_px},
      {"skydome", scene.skydome != nullptr},
      {"skydome_fnv1a64", scene.skydome ? skydome_checksum(*scene.skydome, up) : ""},
      {"frames", frames_json(points, georef)}};
  // Only when set, so that flight.json of straight-ahead flights stays as it was.
  if (view.yaw_deg != 0) sidecar_["head_yaw_deg"] = view.yaw_deg;
  if (view.pitch_deg != 0) sidecar_["head_pitch_deg"] = view.pitch_deg;
  if (view.roll_deg != 0) sidecar_["head_roll_deg"] = view.roll_deg;
  if (access == Access::kReadOnly) return;

  const fs::path out_dir(spec_.out), frames_dir = out_dir / "frames";
  fs::create_directories(frames_dir);
  remove_stale_temporaries(frames_dir.string());
  remove_stale_temporaries(out_dir.string());
  if (sidecar_state() == SidecarState::kDiffers)
    throw InputError(sidecar_path(), 0, "",
                     "the output folder holds frames of a different flight or settings; use another --out or delete it");
  write_file_atomic(sidecar_path(), sidecar_.dump(1) + "\n");
}

std::string FlightJob::sidecar_path() const { return (fs::path(spec_.out) / "flight.json").string(); }

FlightJob::SidecarState FlightJob::sidecar_state() const {
  const std::string path = sidecar_path();
  if (!fs::exists(path)) return SidecarState::kMissing;
  std::ifstream in(path);
  nlohmann::json old;
  try {
    in >> old;
  } catch (const std::exception&) {
    return SidecarState::kDiffers;
  }
  return old == sidecar_ ? SidecarState::kMatches : SidecarState::kDiffers;
}

std::string flight_frame_path(const std::string& out, std::size_t k) {
  return (fs::path(out) / "frames" / frame_name(k)).string();
}

std::string FlightJob::frame_path(std::size_t k) const { return flight_frame_path(spec_.out, k); }

std::vector<std::string> FlightJob::frame_paths() const {
  std::vector<std::string> all;
  for (std::size_t k = 0; k < poses_.size(); ++k) all.push_back(frame_path(k));
  return all;
}

bool FlightJob::frame_done(std::size_t k) const {
  return render::image_size(frame_path(k)) == std::make_pair(width_, height_);
}

void FlightJob::render_frame(const render::Renderer& renderer, std::size_t k) const {
  render::write_image(eye_.paint(renderer.render(eye_, sampler_, poses_.at(k)), spec_.ommatidium_px), frame_path(k));
}

bool FlightJob::complete() const {
  for (std::size_t k = 0; k < poses_.size(); ++k)
    if (!frame_done(k)) return false;
  return true;
}

}  // namespace beeview::session
