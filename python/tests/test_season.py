"""beeview.season: the same manifest, shards, frames and Slurm script as
`beeview season`; the Dask example renders a season like one process."""

import os
import shutil
import subprocess
import sys

import beeview
import beeview.season
from bvtest import DEMO_TRIANGLES, SOURCE_DIR, TempDirTest, cli_ok

DEMO_SEASON = os.path.join(SOURCE_DIR, "data", "seasons", "demo")
DASK_EXAMPLE = os.path.join(SOURCE_DIR, "python", "examples", "dask_season.py")


def make_season(folder):
    """The demo season (3 flights, 77 frames) in `folder`, on the 20k-triangle demo terrain."""
    os.makedirs(folder)
    for f in ("season.json", "hive_approach.csv", "circling.csv"):
        shutil.copy(os.path.join(DEMO_SEASON, f), folder)
    return os.path.join(folder, "season.json")


def frames_of(out):
    files = {}
    for root, _, names in os.walk(out):
        for n in names:
            path = os.path.join(root, n)
            if n != "flight.json":
                with open(path, "rb") as f:
                    files[os.path.relpath(path, out)] = f.read()
    return files


class SeasonShards(TempDirTest):
    def test_flights_frames_and_costs_are_the_manifests(self):
        s = beeview.season.Season(make_season(self.path("s")), demo_triangles=DEMO_TRIANGLES)
        self.assertEqual([(f["name"], f["quality"], f["frames"]) for f in s.flights],
                         [("demo-flight", "balanced", 42), ("hive-approach", "fast", 20), ("circling", "accurate", 15)])
        self.assertEqual(s.total_frames, 77)
        self.assertEqual(s.frame_cost, {"fast": 49 + 160, "balanced": 462 + 160, "accurate": 1024 + 160})
        self.assertEqual(s.total_cost, 42 * 622 + 20 * 209 + 15 * 1184)
        self.assertEqual(s.flights[1]["out"], self.path("s/out/hive-approach"))
        self.assertEqual(s.flights[1]["height_above_ground_m"], 1.5)

    def test_shards_cover_every_frame_once_in_order_and_match_the_plan(self):
        s = beeview.season.Season(make_season(self.path("s")), demo_triangles=DEMO_TRIANGLES)
        shards = [s.shard(i, 4) for i in range(4)]
        items = [w for sh in shards for w in sh]
        self.assertEqual(items, [(f, k) for f, fl in enumerate(s.flights) for k in range(fl["frames"])])
        plan = cli_ok("season", "plan", self.path("s/season.json"), "--calibrate", "0", "--shards", "4",
                      "--demo-triangles", DEMO_TRIANGLES)
        rows = [line.split() for line in plan.splitlines() if line[:2] in ("0/", "1/", "2/", "3/")]
        self.assertEqual([int(r[1]) for r in rows], [len(sh) for sh in shards])

    def test_rendered_shards_equal_the_command_line_and_verify_finds_a_deleted_frame(self):
        cli_ok("season", "render", make_season(self.path("cli")), "--demo-triangles", DEMO_TRIANGLES)
        s = beeview.season.Season(make_season(self.path("py")), demo_triangles=DEMO_TRIANGLES)
        self.assertEqual(len(s.verify()), 77 + 3)  # nothing rendered yet: every frame and sidecar
        reports = [s.render_shard(i, 3) for i in range(3)]
        self.assertEqual(sum(r["rendered"] for r in reports), 77)
        self.assertEqual(sum(r["items"] for r in reports), 77)
        self.assertEqual(s.verify(), [])
        cli = frames_of(self.path("cli/out"))
        self.assertEqual(len(cli), 77)
        self.assertEqual(frames_of(self.path("py/out")), cli)
        again = beeview.season.render_shard(self.path("py/season.json"), 1, 3, demo_triangles=DEMO_TRIANGLES)
        self.assertEqual((again["rendered"], again["kept"]), (0, reports[1]["items"]))
        victim = self.path("py/out/circling/frames/frame_000004.png")
        os.remove(victim)
        self.assertEqual(s.verify(), [{"path": victim, "what": "missing", "flight": "circling"}])

    def test_slurm_script_is_the_command_lines(self):
        manifest = make_season(self.path("s"))
        cli_ok("season", "slurm", manifest, "--shards", "8", "--time", "2:00:00", "--partition", "cpu",
               "--cpus-per-task", "4", "--max-running", "3", "--setup", "module load embree", "--job-name", "bv-2013",
               "--log-dir", self.path("logs"), "--demo-triangles", DEMO_TRIANGLES, "-o", self.path("job.sbatch"))
        with open(self.path("job.sbatch")) as f:
            expected = f.read()
        text = beeview.season.slurm_script(manifest, 8, os.path.realpath(os.environ["BEEVIEW_EXE"]), self.path("logs"),
                                           cpus_per_task=4, partition="cpu", time="2:00:00", job_name="bv-2013",
                                           max_running=3, demo_triangles=DEMO_TRIANGLES,
                                           setup=["module load embree"])
        self.assertEqual(text, expected)
        self.assertIn("#SBATCH --array=0-7%3\n", text)

    def test_a_manifest_with_its_own_scene_loads_without_demo_triangles(self):
        # Not giving demo_triangles must not count as giving it (which is an
        # error for a manifest that names its own scene).
        folder = self.path("own")
        os.makedirs(folder)
        with open(os.path.join(folder, "ground.obj"), "w") as f:
            f.write("v -50 0 -50\nv 50 0 -50\nv 50 0 50\nv -50 0 50\nf 1 3 2\nf 1 4 3\n")
        with open(os.path.join(folder, "walk.csv"), "w") as f:
            f.write("time_s,x_m,y_m,z_m\n0,0,1,0\n2,4,1,0\n")
        manifest = os.path.join(folder, "season.json")
        with open(manifest, "w") as f:
            f.write('{"scene": "ground.obj", "flights": [{"track": "walk.csv", "format": "scene", "fps": 2}]}')
        s = beeview.season.Season(manifest)
        self.assertEqual([f["frames"] for f in s.flights], [4])
        with self.assertRaises(beeview.InputError) as e:
            beeview.season.Season(manifest, demo_triangles=DEMO_TRIANGLES)
        self.assertEqual(e.exception.field, "--demo-triangles")

    def test_errors_name_the_manifest_and_field(self):
        bad = self.path("bad.json")
        with open(bad, "w") as f:
            f.write('{"flights": [{"track": "demo", "fps": -1}]}')
        with self.assertRaises(beeview.InputError) as e:
            beeview.season.Season(bad, demo_triangles=DEMO_TRIANGLES)
        self.assertEqual(str(e.exception), bad + ":1: flights[0].fps: must be in (0, 1000] frames per second")
        self.assertEqual((e.exception.field, e.exception.line), ("flights[0].fps", 1))
        s = beeview.season.Season(make_season(self.path("s")), demo_triangles=DEMO_TRIANGLES)
        with self.assertRaises(beeview.InputError) as e:
            s.shard(4, 4)
        self.assertEqual(str(e.exception), "shard: must be i/N with 0 <= i < N")
        with self.assertRaises(beeview.InputError) as e:
            beeview.season.slurm_script("rel.json", 4, "/b/beeview", "/logs")
        self.assertEqual(str(e.exception), "manifest: must be an absolute path, not 'rel.json'")
        with self.assertRaises(ValueError):
            s.calibrate(0)

    def test_calibrate_measures_every_quality_and_leaves_no_scratch(self):
        s = beeview.season.Season(make_season(self.path("s")), demo_triangles=DEMO_TRIANGLES)
        costs = s.calibrate(1)
        self.assertEqual(sorted(costs), ["accurate", "balanced", "fast"])
        self.assertTrue(all(0 < c < 60 for c in costs.values()), costs)
        self.assertFalse(os.path.exists(self.path("s/out")))  # the calibration renders into a scratch folder


class DaskSeason(TempDirTest):
    def test_the_dask_example_renders_the_frames_of_one_process(self):
        cli_ok("season", "render", make_season(self.path("cli")), "--demo-triangles", DEMO_TRIANGLES)
        manifest = make_season(self.path("dask"))
        p = subprocess.run([sys.executable, DASK_EXAMPLE, manifest, "--workers", "2", "--shards", "4",
                            "--demo-triangles", str(DEMO_TRIANGLES)],
                           capture_output=True, text=True, timeout=600, cwd=self.tmp)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("all 77 frames present and complete", p.stdout)
        self.assertEqual(sorted(line.split(":")[0] for line in p.stdout.splitlines() if line.startswith("beeview-shard")),
                         [f"beeview-shard-{i}-of-4" for i in range(4)])
        self.assertEqual(frames_of(self.path("dask/out")), frames_of(self.path("cli/out")))
