"""The option-space test's inputs (option_space.py): the small scenes, eyes,
tracks and manifests made once per run, the valid values of options whose
type says too little, and each command's base runs."""
import base64
import json
import os
import shutil
import struct
import subprocess


class Fixtures:
    """Small inputs made once per run in a private folder."""

    def __init__(self, exe, src, root):
        self.exe, self.src, self.root = exe, src, root
        self.demo = os.path.join(root, "demo", "scene.obj")
        run = lambda *a: subprocess.run([exe, *a], cwd=root, capture_output=True, text=True, check=True)
        run("demo-scene", "--out", "demo", "--triangles", "10000", "--texture-px", "64")
        self.canvas = os.path.join(src, "data", "test_canvas", "test_scene.obj")
        run("eye", "generate", "-o", "full.csv")
        with open(os.path.join(root, "full.csv")) as f:
            rows = f.read().splitlines()
        self.eye_csv = os.path.join(root, "small.csv")
        with open(self.eye_csv, "w") as f:
            f.write("\n".join(rows[::40]) + "\n")
        self.eye_csv2 = os.path.join(root, "small2.csv")
        with open(self.eye_csv2, "w") as f:
            f.write("\n".join(rows[::37]) + "\n")
        self.eye_file = os.path.join(root, "small.eye")
        run("eye", "export", "--eye", self.eye_csv, "-o", self.eye_file)
        self.species = os.path.join(src, "data", "species", "template.json")
        # Seidl's border with every azimuth 3 degrees wider: a table that differs from the built-in one.
        with open(os.path.join(src, "data", "borders", "seidl1981_honeybee.csv")) as f:
            lines = f.read().splitlines()
        wider = [lines[0]]
        for line in lines[1:]:
            cells = line.split(",")
            wider.append(",".join(c if i % 2 == 0 or not c.strip() else "%.6g" % (float(c) + 3)
                                  for i, c in enumerate(cells)))
        self.border_table = self.write("wider_border.csv", "\n".join(wider) + "\n")
        self.effects = self.write("haze.effects.json", '{"haze": {"distance_m": 40}}\n')
        self.skydome = os.path.join(root, "demo", "scene.skydome.json")
        # The demo's skydome turned by 90 degrees: another skydome than the scene's own.
        with open(self.skydome) as f:
            sky = json.load(f)
        sky["heading_deg"] = sky.get("heading_deg", 0) + 90
        self.skydome2 = self.write("demo/turned.skydome.json", json.dumps(sky) + "\n")
        self.track = self.write("track.csv", "time_s,x_m,y_m,z_m\n0,0,0,0\n1,4,0,-3\n2,8,0,-5\n")
        self.radar_track = self.write("radar.csv", "time_s,x_m,y_m\n0,0,0\n1,3,4\n2,6,7\n")
        self.radar_track2 = self.write("radar2.csv", "time_s,x_m,y_m\n0,0,0\n1,-3,4\n2,-6,7\n")
        self.am_eye = os.path.join(src, "data", "eyes", "AM_60185-real.eye")
        demo_dir = os.path.join(root, "demo")
        # Season outputs are relative to the manifest: each run gets its own copy ("season.json").
        self.write("season.json", json.dumps({"flights": [
            {"name": "a", "track": self.radar_track, "fps": 1, "quality": "fast", "out": "out/a"}]}) + "\n")
        self.manifest = "season.json"
        self.demo_dir = demo_dir
        # The demo with an effects sidecar (for --no-effects), and a flat ground plane.
        shutil.copytree(demo_dir, os.path.join(root, "demo_fx"))
        self.demo_fx = os.path.join(root, "demo_fx", "scene.obj")
        self.write("demo_fx/scene.effects.json", '{"haze": {"distance_m": 25}}\n')
        self.ground = self.write("ground.obj", "v -50 0 -50\nv 50 0 -50\nv 50 1 50\nv -50 0 50\nf 1 2 3\nf 1 3 4\n")
        # The same ground as glTF, with a compound-eye camera "cam" (the small .eye file) for --gltf-camera.
        ground = struct.pack("<12f", -50, 0, -50, 50, 0, -50, 50, 1, 50, -50, 0, 50) + struct.pack("<6I", 0, 1, 2, 0, 2, 3)
        self.gltf = self.write("ground.gltf", json.dumps({
            "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
            "nodes": [{"mesh": 0}, {"camera": 0, "translation": [3, 8, -4]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                          {"bufferView": 1, "componentType": 5125, "count": 6, "type": "SCALAR"}],
            "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
            "buffers": [{"byteLength": 72, "uri": "data:application/octet-stream;base64," +
                         base64.b64encode(ground).decode()}],
            "cameras": [{"name": "cam", "type": "perspective", "perspective": {"yfov": 1, "znear": 0.01},
                         "extras": {"compound-eye": "true", "compound-structure": "small.eye"}}]}))
        # Two tiny field sites (docs/field-sites.md): 16 x 16 posts of 2 m (32 m a side, around the point
        # EPSG:25832,491420,5629290 that the demo world holds too) and the same hills at 3 m posts. The
        # first one's orthophoto has 0.25 m pixels, so that a bee's ray cones span several of them at a
        # few metres (--texture-filter filtered differs from bilinear).
        run("demo-site", "--out", "site", "--dem-size", "16", "--post-m", "2", "--ortho-per-post", "8")
        run("demo-site", "--out", "site3", "--dem-size", "16", "--post-m", "3", "--ortho-per-post", "1")
        self.dem, self.ortho = os.path.join(root, "site", "dem.tif"), os.path.join(root, "site", "ortho.tif")
        self.dem3, self.ortho3 = os.path.join(root, "site3", "dem.tif"), os.path.join(root, "site3", "ortho.tif")
        # Receptor signals (docs/receptors.md): spectra valid on every scene (no material names), a grey
        # adapting reflectance, and the honeybee with its UV receptor moved to 360 nm.
        self.spectra = self.write("uv.spectra.json", '{"uv_fraction": 0.6}\n')
        self.grey = self.write("grey.csv", "wavelength_nm,reflectance\n300,0.5\n700,0.5\n")
        with open(os.path.join(src, "data", "species", "honeybee.json")) as f:
            bee = json.load(f)
        bee["receptors"][0]["lambda_max_nm"] = 360
        self.species_uv360 = self.write("bee_uv360.json", json.dumps(bee) + "\n")

    def write(self, name, text):
        path = os.path.join(self.root, name)
        with open(path, "w") as f:
            f.write(text)
        return path


def table(fx):
    """Valid values for options whose type says too little (files, vectors, free text)."""
    return {
        "--scene": [fx.ground], "--eye": [fx.eye_csv2], "--acceptance-deg": ["4"], "--eye-file": [fx.eye_file], "--species": [fx.species],
        "--border-table": [fx.border_table], "--effects": [fx.effects], "--skydome": [fx.skydome2],
        "--track": [fx.radar_track2], "--against": [os.path.join(fx.src, "data", "eyes", "AM_60186-real.eye")], "--format": ["eye"], "manifest": [fx.manifest],
        "--agent": ["sub/a.csv", "sub/a.npy"], "--movie": ["sub/m.mp4"], "--track-format": ["scene"],
        "--position": ["3,8,-4"], "--at-lla": ["50.8155,8.8786,250"], "--at-utm": ["32n,491420,5629295,250"],
        "--at-radar": ["10,20", "10,20,6"], "--heading": ["90"], "--direction": ["1,-0.2,0", "0,-1,0"],
        "--look-at": ["20,0,-20"], "--up": ["0.3,1,0"], "--eye-offset": ["0.4,0,0"], "--sun": ["135,35"],
        "--background": ["0.1,0.9,0.2"], "--haze": ["30"], "--eye-scale-m-per-mm": ["0.01"],
        "--name": ["Test bee"], "--credit": ["a test"], "--shard": ["0/2"], "--partition": ["batch"],
        "--time": ["10"], "--log-dir": ["logs2"], "--job-name": ["bvtest"], "--beeview": ["/usr/bin/true"],
        "--setup": ["module load embree"], "--counts": ["4,16"], "--methods": ["square"], "--distances": ["2,1"],
        "--seed": ["7"], "--from": ["-20"], "--to": ["20"], "--step": ["2"], "--fps": ["2"],
        "--reference-samples": ["200"], "--demo-triangles": ["12000"], "--triangles": ["12000"],
        "--gltf-camera": ["cam"], "--dem": [fx.dem, fx.dem3], "--ortho": [fx.ortho, fx.ortho3], "file": [fx.dem3, fx.ground],
        # Inside the demo world and the field sites; without H the camera stands above the ground.
        "--at-crs": ["EPSG:25832,491420,5629295", "EPSG:4326,8.8786,50.8155,250"], "--crs": ["EPSG:32632"],
        "--spectra": [fx.spectra], "--illuminant": ["equal-energy"], "--adapt-to": [fx.grey],
        # Per command (command, option): where one name means another thing.
        ("sun", "--time"): ["2026-12-21T09:00:00+01:00"], ("sun", "--at-lla"): ["-33.9,18.4,10"], ("render", "--time"): ["2026-06-21T16:00:00+02:00"], ("receptors", "--species"): [fx.species_uv360],
    }


def table_for(tab, path):
    """The valid values for one command: the table's, with its (command, option) entries."""
    out = {k: v for k, v in tab.items() if isinstance(k, str)}
    out.update({k[1]: v for k, v in tab.items() if isinstance(k, tuple) and k[0] == path})
    return out


# Options added to a run so that an option can act at all (not CLI11 needs),
# and options taken out of the base run for it.
def requires(fx):
    return {"--sun-ambient": ["--sun", "135,35"],
            "--spectra": ["--channels", "receptors"], "--illuminant": ["--channels", "receptors"],
            "--adapt-to": ["--channels", "receptors"],
            "--no-shadows": ["--sun", "135,3"],  # a low sun: the trees' and hills' long shadows are in every view
            "--no-effects": ["--scene", fx.demo_fx],
            "--eye-scale-m-per-mm": ["--eye-file", fx.eye_file], "--track-format": ["--track", fx.track],
            "--distances": ["--position", "0,3,10", "--look-at", "0,2,0"], "--nodes": ["--calibrate", "1"],
            "--gltf-camera": ["--scene", fx.gltf],
            "--ortho": ["--dem", fx.dem],
            # scene info's --ortho drapes the other site's orthophoto on the base's DEM.
            ("scene info", "--ortho"): [],
            # A plain OBJ has no georeference: the flight's track in scene coordinates.
            ("flight", "--scene"): ["--track", fx.track, "--track-format", "scene"],
            # The field site has no radar: the track in scene coordinates, within its 32 m.
            ("flight", "--dem"): ["--track", fx.track, "--track-format", "scene"],
            ("flight", "--ortho"): ["--dem", fx.dem, "--track", fx.track, "--track-format", "scene"]}


REMOVES = {"--movie": ["--no-movie"], "--demo-triangles": ["--scene"], "--dem": ["--scene", "--demo-triangles"]}
# Options taken out of the base run and of its reference, because they exclude
# the option tested: the benchmarks' small --eye CSV excludes the zone model's
# options and --eye-file.
EYE_MODEL = ["--eye"]
REMOVES_FROM_BOTH = {n: EYE_MODEL for n in ("--border", "--border-table", "--profile", "--zone3-factor", "--species",
                                           "--eye-file", "--eye-scale-m-per-mm")}
# --ortho is measured against its DEM alone (the base's scene taken out of both).
REMOVES_FROM_BOTH["--ortho"] = ["--scene", "--demo-triangles"]


def bases(fx):
    """Per command: the fast base runs (name -> argv), the first one the main one."""
    d, c = fx.demo, fx.canvas
    render = {
        "demo": ["render", "--scene", d, "--quality", "fast", "-o", "out.png"],
        "plain-obj": ["render", "--scene", c, "--position", "0.2,0.1,1.5", "--quality", "fast", "-o", "out.png"],
        "eye-file": ["render", "--scene", d, "--eye-file", fx.eye_file, "--quality", "fast", "-o", "out.png"],
        "pinhole": ["render", "--scene", d, "--camera", "pinhole", "--width", "40", "--height", "30", "-o", "out.png"],
        "panoramic": ["render", "--scene", d, "--camera", "panoramic", "--width", "60", "-o", "out.png"],
        # A field site (DEM and orthophoto): every render option on a terrain scene too.
        "field-site": ["render", "--dem", fx.dem, "--ortho", fx.ortho, "--quality", "fast", "-o", "out.png"],
    }
    return {
        "eye generate": {"main": ["eye", "generate", "-o", "out.csv"]},
        "eye border": {"main": ["eye", "border", "--from", "-10", "--to", "10", "--step", "5", "-o", "out.csv"]},
        "eye plot": {"main": ["eye", "plot", "-o", "out.png"]},
        "eye export": {"main": ["eye", "export", "-o", "out.eye"]},
        "eye fit-border": {"main": ["eye", "fit-border", "-o", "fit.json"]},
        "eye validate": {"main": ["eye", "validate", "-o", "val"]},
        "eye fit-species": {"main": ["eye", "fit-species", "--against", fx.am_eye, "-o", "sp.json"]},
        "demo-scene": {"main": ["demo-scene", "--out", "d", "--triangles", "10000", "--texture-px", "16"]},
        "render": render,
        "bench render": {"main": ["bench", "render", "--scene", d, "--quality", "fast", "--views", "1"]},
        "bench accuracy": {"main": ["bench", "accuracy", "--scene", d, "--eye", fx.eye_csv, "--counts", "1",
                                    "--methods", "disk", "--runs", "1", "--reference-samples", "100", "--out", "acc"]},
        "bench effects": {"main": ["bench", "effects", "--scene", d, "--eye", fx.eye_csv, "--quality", "fast",
                                   "--runs", "3"]},
        "bench season": {"main": ["bench", "season", fx.manifest, "--demo-triangles", "12000", "--shards", "1",
                                  "--repeat", "1"]},
        "flight": {"main": ["flight", "--scene", d, "--quality", "fast", "--no-movie", "--out", "fl",
                            "--track", fx.radar_track, "--fps", "1"]},
        "season plan": {"main": ["season", "plan", fx.manifest, "--demo-triangles", "12000", "--calibrate", "0"]},
        "season render": {"main": ["season", "render", fx.manifest, "--demo-triangles", "12000"]},
        "season verify": {"main": ["season", "verify", fx.manifest, "--demo-triangles", "12000"]},
        "season slurm": {"main": ["season", "slurm", fx.manifest, "--demo-triangles", "12000", "--shards", "2",
                                  "-o", "job.sbatch"]},
        "help-tree": {"main": ["help-tree"]},
        "demo-site": {"main": ["demo-site", "--out", "site", "--dem-size", "16", "--ortho-per-post", "1"]},
        "receptors": {"main": ["receptors", "-o", "out.csv"]},
        "sun": {"main": ["sun", "--at-lla", "50.8155,8.8786,250", "--time", "2026-06-21T10:30:00Z"]},
        "scene info": {"main": ["scene", "info", fx.dem], "obj": ["scene", "info", fx.canvas],
                       "gltf": ["scene", "info", fx.gltf]},
    }


# Commands that share the view options with render: their own options are
# tested like render's; the shared ones (parsed and checked by the same code,
# whose boundary and invalid values render tests) only with valid values, for
# their effect on this command, except those with a meaning of its own.
SHARED_WITH_RENDER = {"bench render", "bench accuracy", "bench effects", "flight"}
OWN_MEANING = {"flight": {"--yaw", "--pitch", "--roll", "--height-above-ground"}}
