// One flight's frames: the poses along a track, its output folder (frames/,
// flight.json) and the rendering of any subset of its frames, resumably
// (a complete frame on disk is kept) and atomically. Shared by
// `beeview flight` and `beeview season`.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/renderer.h"
#include "beeview/render/sampler.h"
#include "beeview/session/view_setup.h"

namespace beeview::session {

// The built-in demo flight (data/tracks/demo_flight.csv) and its label.
extern const char* const kDemoTrackCsv;
inline constexpr const char* kDemoTrackLabel = "<built-in demo flight>";

struct FlightSpec {
  std::string track_text;   // the track CSV's text
  std::string track_label;  // its path, or kDemoTrackLabel
  std::string format = "radar";           // radar, lla, utm, scene (geo::parse_track_format)
  double fps = 10;                        // frames per second of track time, (0, 1000]
  double height_above_ground_m = 2;       // for fixes without a height, [0, 10000]
  int ommatidium_px = 4;                  // [1, 64]
  std::string out;                        // output folder
};

// <out>/frames/frame_NNNNNN.png: where frame k of a flight goes.
std::string flight_frame_path(const std::string& out, std::size_t k);

// How many frames the track gives at spec.fps, without loading a scene.
// georef: the scene's georeference (null if none; track formats that need
// one then throw InputError).
std::size_t count_flight_frames(const FlightSpec& spec, const geo::GeoReference* georef);

class FlightJob {
 public:
  enum class Access { kWrite, kReadOnly };
  enum class SidecarState { kMissing, kMatches, kDiffers };
  // Parses the track, puts each frame above the scene's ground and (kWrite)
  // creates <out>/frames, removes dead processes' temporaries there and
  // writes <out>/flight.json (every frame's pose and the settings); throws
  // InputError when <out> holds frames of another flight or other settings.
  // kReadOnly touches no file (verify). scene, eye and sampler must outlive
  // the job; `view` names the eye files in the sidecar.
  FlightJob(FlightSpec spec, const LoadedScene& scene, const render::CompoundEye& eye, const render::Sampler& sampler,
            const ViewOptions& view, Access access = Access::kWrite);

  const FlightSpec& spec() const { return spec_; }
  std::size_t frame_count() const { return poses_.size(); }
  double duration_s() const { return static_cast<double>(poses_.size()) / spec_.fps; }
  std::string frame_path(std::size_t k) const;  // <out>/frames/frame_NNNNNN.png
  std::vector<std::string> frame_paths() const;
  int frame_width() const { return width_; }
  int frame_height() const { return height_; }
  // A complete frame k of the right size is on disk.
  bool frame_done(std::size_t k) const;
  // Renders frame k and writes it atomically.
  void render_frame(const render::Renderer& renderer, std::size_t k) const;
  bool complete() const;
  // <out>/flight.json, and whether the one on disk is this flight's (same
  // track, settings and poses).
  std::string sidecar_path() const;
  SidecarState sidecar_state() const;
  // What the user should know, e.g. frames with no ground below them
  // (outside the scene or over holes: their height is held at the last
  // ground seen).
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  FlightSpec spec_;
  const render::CompoundEye& eye_;
  const render::Sampler& sampler_;
  std::vector<render::Pose> poses_;
  int width_ = 0, height_ = 0;
  nlohmann::json sidecar_;
  std::vector<std::string> notes_;
};

}  // namespace beeview::session
