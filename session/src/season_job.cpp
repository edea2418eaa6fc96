#include "beeview/session/season_job.h"

#include <chrono>
#include <filesystem>

#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"

namespace beeview::session {
namespace {
namespace fs = std::filesystem;

FlightSpec spec_of(const SeasonFlight& f) {
  FlightSpec s;
  s.track_text = f.track == "demo" ? std::string(kDemoTrackCsv) : read_text_file(f.track);
  s.track_label = f.track == "demo" ? std::string(kDemoTrackLabel) : f.track;
  s.format = f.format;
  s.fps = f.fps;
  s.height_above_ground_m = f.height_above_ground_m;
  s.out = f.out;
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs f; an InputError without a file is the flight's, so it gets the manifest and flights[i] as its place.
template <class F>
auto in_flight(const std::string& manifest, std::size_t i, const SeasonFlight& flight, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    const std::string& name = flight.name;
    const std::string where = " (flight '" + name + "')";
    if (!e.file().empty())  // the track's own error
      throw InputError(e.file(), e.line(), e.field(),
                       e.reason() + " (flight '" + name + "', flights[" + std::to_string(i) + "] of " + manifest + ")");
    throw InputError(manifest, flight.line, "flights[" + std::to_string(i) + "]" + (e.field().empty() ? "" : "." + e.field()),
                     e.reason() + where);
  }
}

}  // namespace

ScratchFolder::ScratchFolder(const std::string& what)
    : path_(temporary_path_for((fs::temp_directory_path() / ("beeview-" + what)).string())) {
  fs::create_directories(path_);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

SeasonJob::SeasonJob(const std::string& manifest, std::optional<long> demo_triangles, const MessageSink& messages) {
  season_ = load_season(manifest);
  if (demo_triangles && (!season_.scene.empty() || !season_.dem.empty()))
    throw OptionError("--demo-triangles", "sizes the demo terrain; " + manifest + " names its own scene (" +
                                              (season_.scene.empty() ? season_.dem : season_.scene) + ")");
  for (std::size_t i = 0; i < season_.flights.size(); ++i)  // bad tracks fail before the scene load
    specs_.push_back(in_flight(manifest, i, season_.flights[i], [&] { return spec_of(season_.flights[i]); }));
  if (!season_.scene.empty()) view_.scene = season_.scene;
  if (!season_.dem.empty()) view_.dem = season_.dem;
  if (!season_.ortho.empty()) view_.ortho = season_.ortho;
  view_.demo_triangles = demo_triangles.value_or(render::kDefaultDemoTriangles);
  // Frame counts need only the georeference: every manifest error comes
  // before the scene is generated or read (also with an empty demo cache).
  const std::unique_ptr<geo::GeoReference> georef = load_georeference(view_);
  for (std::size_t i = 0; i < specs_.size(); ++i)
    frames_.push_back(in_flight(manifest, i, season_.flights[i],
                                [&] { return count_flight_frames(specs_[i], georef.get()); }));
  scene_ = load_scene(view_, messages);
  eye_ = std::make_unique<render::CompoundEye>(make_eye(view_, messages));
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const SeasonFlight& f = season_.flights[i];
    costs_.push_back(season_.frame_cost.at(f.quality));
    ViewOptions v = view_;
    v.quality = f.quality;
    samplers_.push_back(make_sampler(v));
  }
}

SeasonJob::~SeasonJob() = default;

std::size_t SeasonJob::total_frames() const {
  std::size_t n = 0;
  for (const std::size_t f : frames_) n += f;
  return n;
}

double SeasonJob::total_cost() const {
  double c = 0;
  for (std::size_t f = 0; f < frames_.size(); ++f) c += costs_[f] * static_cast<double>(frames_[f]);
  return c;
}

int SeasonJob::frame_width() const { return eye_->image_width(FlightSpec().ommatidium_px); }
int SeasonJob::frame_height() const { return eye_->image_height(FlightSpec().ommatidium_px); }

std::vector<WorkItem> SeasonJob::shard(int i, int n) const { return shard_items(frames_, costs_, i, n); }

SeasonJob::ShardReport SeasonJob::render_shard(int i, int n,
                                               const std::function<void(std::size_t, std::size_t)>& progress) const {
  const std::vector<WorkItem> items = shard(i, n);
  render::Renderer renderer(*scene_.scene);
  configure_renderer(renderer, scene_);
  std::map<std::size_t, std::unique_ptr<FlightJob>> jobs;  // created when the shard reaches the flight
  ShardReport r;
  r.items = items.size();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const WorkItem& w = items[k];
    auto& job = jobs[w.flight];
    if (!job) job = std::make_unique<FlightJob>(specs_[w.flight], scene_, *eye_, samplers_[w.flight], view_);
    if (job->frame_done(w.frame)) {
      ++r.kept;
    } else {
      job->render_frame(renderer, w.frame);
      ++r.rendered;
    }
    r.cost += w.cost;
    if (progress) progress(k + 1, items.size());
  }
  r.seconds = seconds_since(t0);
  r.flights = jobs.size();
  return r;
}

std::vector<SeasonJob::Problem> SeasonJob::verify() const {
  std::vector<Problem> problems;
  const auto expected = std::make_pair(frame_width(), frame_height());
  for (std::size_t f = 0; f < specs_.size(); ++f) {
    const std::string& name = season_.flights[f].name;
    // The sidecar must be this flight's: frames of another track, quality or height are not its frames.
    const FlightJob job(specs_[f], scene_, *eye_, samplers_[f], view_, FlightJob::Access::kReadOnly);
    const auto state = job.sidecar_state();
    if (state == FlightJob::SidecarState::kMissing) problems.push_back({job.sidecar_path(), "missing", name});
    if (state == FlightJob::SidecarState::kDiffers)
      problems.push_back({job.sidecar_path(),
                          "another flight's or other settings' (track, quality, height, eye, scene or effects differ from the manifest)",
                          name});
    for (std::size_t k = 0; k < frames_[f]; ++k) {
      const std::string path = flight_frame_path(specs_[f].out, k);
      const auto size = render::image_size(path);
      if (size == expected) continue;
      if (size == std::make_pair(0, 0))
        problems.push_back({path, fs::exists(path) ? "not a readable image" : "missing", name});
      else
        problems.push_back({path,
                            std::to_string(size.first) + "x" + std::to_string(size.second) + ", expected " +
                                std::to_string(expected.first) + "x" + std::to_string(expected.second),
                            name});
    }
  }
  return problems;
}

std::map<std::string, double> SeasonJob::calibrate(int frames) const {
  if (frames < 1) throw InputError("", 0, "calibrate", "must be >= 1 frame");
  const ScratchFolder scratch("plan");
  std::map<std::string, double> seconds_per_frame;
  render::Renderer renderer(*scene_.scene);
  configure_renderer(renderer, scene_);
  for (std::size_t f = 0; f < specs_.size(); ++f) {
    const std::string& q = season_.flights[f].quality;
    if (seconds_per_frame.count(q) || frames_[f] == 0) continue;
    FlightSpec spec = specs_[f];
    spec.out = scratch.path() + "/" + q;
    const FlightJob job(spec, scene_, *eye_, samplers_[f], view_);
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(frames), job.frame_count());
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < n; ++k) job.render_frame(renderer, k);
    seconds_per_frame[q] = seconds_since(t0) / static_cast<double>(n);
  }
  return seconds_per_frame;
}

void SeasonJob::set_output_root(const std::string& root) {
  for (std::size_t f = 0; f < specs_.size(); ++f)
    specs_[f].out = season_.flights[f].out = (fs::path(root) / season_.flights[f].name).string();
}

}  // namespace beeview::session
