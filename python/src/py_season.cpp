// beeview.season: a season's shards from Python (plan, render one shard,
// verify, the Slurm script): the same SeasonJob as `beeview season`.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include <optional>

#include "bindings.h"
#include "beeview/session/season_job.h"

namespace beeview::python {
namespace {

py::dict report_dict(const session::SeasonJob::ShardReport& r) {
  py::dict d;
  d["items"] = r.items, d["flights"] = r.flights, d["rendered"] = r.rendered, d["kept"] = r.kept;
  d["cost"] = r.cost, d["seconds"] = r.seconds;
  return d;
}

}  // namespace

void bind_season(py::module_& m) {
  using session::SeasonJob;
  py::class_<SeasonJob> s(m, "Season",
                          "A season manifest loaded for work: its scene, eye, flights, frames and shards "
                          "(docs/seasons.md).");
  s.def(py::init([](const std::string& manifest, std::optional<long> demo_triangles) {
          py::gil_scoped_release nogil;
          return std::make_unique<SeasonJob>(manifest, demo_triangles, stderr_messages());
        }),
        py::arg("manifest"), py::arg("demo_triangles") = py::none(),
        "loads the manifest, its tracks, the scene and the eye; InputError names the file and field");
  s.def_property_readonly(
      "flights",
      [](const SeasonJob& j) {
        py::list out;
        for (std::size_t f = 0; f < j.season().flights.size(); ++f) {
          const auto& fl = j.season().flights[f];
          py::dict d;
          d["name"] = fl.name, d["track"] = fl.track, d["format"] = fl.format, d["fps"] = fl.fps;
          d["height_above_ground_m"] = fl.height_above_ground_m, d["quality"] = fl.quality, d["out"] = fl.out;
          d["frames"] = j.frames_per_flight()[f], d["cost_per_frame"] = j.cost_per_frame()[f];
          out.append(d);
        }
        return out;
      },
      "one dict per flight: the manifest's fields (paths resolved), frames and cost_per_frame");
  s.def_property_readonly("total_frames", &SeasonJob::total_frames);
  s.def_property_readonly("total_cost", &SeasonJob::total_cost, "estimated cost of all frames (relative units)");
  s.def_property_readonly("frame_cost", [](const SeasonJob& j) { return j.season().frame_cost; },
                          "relative cost of a frame per quality, which the shards balance");
  s.def(
      "shard",
      [](const SeasonJob& j, int i, int n) {
        py::list out;
        for (const auto& w : j.shard(i, n)) out.append(py::make_tuple(w.flight, w.frame));
        return out;
      },
      py::arg("i"), py::arg("n"),
      "the work items of shard i of n: (flight index, frame) pairs, deterministic and balanced by cost");
  s.def(
      "render_shard",
      [](const SeasonJob& j, int i, int n) {
        SeasonJob::ShardReport r;
        {
          py::gil_scoped_release nogil;
          r = j.render_shard(i, n);
        }
        return report_dict(r);
      },
      py::arg("i"), py::arg("n"),
      "renders the frames of shard i of n not yet complete on disk (atomic, resumable); returns "
      "{items, flights, rendered, kept, cost, seconds}");
  s.def(
      "verify",
      [](const SeasonJob& j) {
        std::vector<SeasonJob::Problem> problems;
        {
          py::gil_scoped_release nogil;
          problems = j.verify();
        }
        py::list out;
        for (const auto& p : problems) {
          py::dict d;
          d["path"] = p.path, d["what"] = p.what, d["flight"] = p.flight;
          out.append(d);
        }
        return out;
      },
      "every missing or invalid frame and flight.json, as {path, what, flight}; empty when complete");
  s.def(
      "calibrate",
      [](const SeasonJob& j, int frames) {
        if (frames < 1) throw py::value_error("frames: must be >= 1");
        py::gil_scoped_release nogil;
        return j.calibrate(frames);
      },
      py::arg("frames") = 3, "seconds per frame of each quality used, measured on this machine");

  m.def(
      "slurm_script",
      [](const std::string& manifest, int shards, const std::string& beeview, const std::string& log_dir,
         int cpus_per_task, const std::string& partition, const std::string& time, const std::string& job_name,
         int max_running, long demo_triangles, const std::vector<std::string>& setup) {
        session::SlurmJob job;
        job.manifest = manifest, job.shards = shards, job.beeview = beeview, job.log_dir = log_dir;
        job.cpus_per_task = cpus_per_task, job.partition = partition, job.time = time, job.job_name = job_name;
        job.max_running = max_running, job.demo_triangles = demo_triangles, job.setup = setup;
        return session::slurm_script(job);
      },
      py::arg("manifest"), py::arg("shards"), py::arg("beeview"), py::arg("log_dir"), py::arg("cpus_per_task") = 2,
      py::arg("partition") = "", py::arg("time") = "", py::arg("job_name") = "beeview", py::arg("max_running") = 0,
      py::arg("demo_triangles") = 0, py::arg("setup") = std::vector<std::string>{},
      "the text of `beeview season slurm`'s job-array script (absolute paths; InputError names a bad field)");
}

}  // namespace beeview::python
