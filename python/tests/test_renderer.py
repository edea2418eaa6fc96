"""beeview.Renderer: construction, camera, settings, the API's coverage by the tests.

Images and agent arrays: test_renderer_output.py; errors and threads: test_renderer_errors.py.
"""

import os
import unittest

import numpy as np

import beeview
from bvtest import CANVAS, DEMO_TRIANGLES, TempDirTest, canvas, cli_ok

EYE_CSV = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "ommatidia_reference_linear.csv")
EYE_FILE = os.path.join(os.path.dirname(CANVAS), "..", "eyes", "1000-equidistant.eye")


class Construction(unittest.TestCase):
    def test_default_is_the_command_lines_default_view_of_the_demo_terrain(self):
        r = beeview.Renderer(demo_triangles=DEMO_TRIANGLES)
        s = r.settings()
        self.assertEqual(s["mode"], "bee")
        self.assertTrue(s["georeferenced"])
        self.assertEqual(s["ommatidia"], 2 * 5464)  # the clean honeybee eye, both eyes
        self.assertEqual((s["quality"], s["num_samples"], s["samples_traced"], s["sampler"]), ("balanced", 462, 441, "disk"))
        self.assertEqual(s["acceptance_angle"], 2.6)
        np.testing.assert_array_equal(r.direction, [0, 0, -1])
        # 5 m above the ground below the scene's centre (x = z = 0).
        self.assertEqual((r.position[0], r.position[2]), (0.0, 0.0))
        self.assertAlmostEqual(r.measure_distance(r.position, [0, -1, 0]), 5.0, places=5)
        self.assertTrue(s["scene"].endswith(f"demo-scene-v3-{DEMO_TRIANGLES}/scene.obj"), s["scene"])

    def test_eye_from_a_csv_an_array_and_a_eye_file(self):
        from_csv = beeview.Renderer(CANVAS, eye=EYE_CSV)
        dirs = beeview.eye.load_ommatidia(EYE_CSV)
        self.assertEqual(dirs.shape, (5440, 2))
        self.assertEqual(from_csv.settings()["ommatidia"], 2 * 5440)
        from_array = beeview.Renderer(CANVAS, eye=dirs[:100])
        self.assertEqual(from_array.settings()["ommatidia"], 200)
        a = from_array.render_agent()
        np.testing.assert_array_equal(a["azimuth"][100:], dirs[:100, 0])   # right eye as given
        np.testing.assert_array_equal(a["azimuth"][:100], -dirs[:100, 0])  # left eye mirrored
        from_eye_file = beeview.Renderer(CANVAS, eye=EYE_FILE)
        self.assertEqual(from_eye_file.settings()["ommatidia"], 1000)

    def test_settings_as_keywords_properties_and_thesis_setters(self):
        r = beeview.Renderer(CANVAS, mode="pinhole", pinhole_fov=80, pinhole_width=64, pinhole_height=48,
                             quality="fast", ommatidium_size=2, background=(0, 0, 0))
        self.assertEqual((r.mode, r.pinhole_fov, r.pinhole_width, r.pinhole_height), ("pinhole", 80.0, 64, 48))
        self.assertEqual((r.quality, r.num_samples, r.samples_traced), ("fast", 49, 49))
        self.assertEqual(r.ommatidium_size, 2)
        self.assertEqual(r.background, (0.0, 0.0, 0.0))
        r.set_pinhole_fov(30)
        r.set_mode(beeview.Renderer.Panoramic)
        self.assertEqual((r.pinhole_fov, r.mode), (30.0, "panoramic"))
        with self.assertRaisesRegex(TypeError, "unknown settings \\['pinhole_fob'\\]"):
            beeview.Renderer(CANVAS, pinhole_fob=80)

    def test_repr_names_scene_mode_and_pose(self):
        r = canvas()
        self.assertRegex(repr(r), r"beeview.Renderer\(scene='.*test_scene.obj', mode='bee', ommatidia=10928, "
                                  r"position=\[0.0, 0.0, 3.0\], direction=\[")

    def test_a_scene_without_ground_below_its_centre_starts_at_its_centre(self):
        with TempDirTest.scratch() as tmp:
            obj = os.path.join(tmp, "wall.obj")
            with open(obj, "w") as f:  # a vertical quad at x 4..6, y 1..3, z = -2: no ground below its centre
                f.write("v 4 1 -2\nv 6 1 -2\nv 6 3 -2\nv 4 3 -2\nf 1 2 3 4\n")
            r = beeview.Renderer(obj, num_samples=1)
            np.testing.assert_array_equal(r.position, [5, 2, -2])


class Camera(unittest.TestCase):
    def setUp(self):
        self.r = beeview.Renderer(CANVAS, num_samples=1, position=[0, 0, 3])  # looks along -z, up +y

    def assertVec(self, actual, expected):
        np.testing.assert_allclose(actual, expected, atol=1e-12)

    def test_position_direction_and_up(self):
        r = self.r
        self.assertVec(r.position, [0, 0, 3])
        r.direction = [3, 0, -4]  # any length
        self.assertVec(r.direction, [0.6, 0, -0.8])
        self.assertVec(r.up, [0, 1, 0])
        r.up = [1, 0, 0]  # the up hint; the direction stays
        self.assertVec(r.direction, [0.6, 0, -0.8])
        self.assertVec(r.up, [0.8, 0, 0.6])

    def test_look_at_points_the_camera_at_the_target(self):
        self.r.look_at([3, 0, -1])
        self.assertVec(self.r.direction, [0.6, 0, -0.8])  # not away from it (thesis bug)

    def test_rotations_are_about_the_cameras_own_axes(self):
        r = self.r
        r.rotate_left(90)
        self.assertVec(r.direction, [-1, 0, 0])
        r.rotate_right(90)
        self.assertVec(r.direction, [0, 0, -1])
        r.rotate_up(30)
        self.assertVec(r.direction, [0, 0.5, -np.sqrt(3) / 2])
        r.rotate_down(30)
        r.roll_right(90)  # right side down: up turns to the right
        self.assertVec(r.up, [1, 0, 0])
        self.assertVec(r.direction, [0, 0, -1])
        # Camera axes, not world axes: after the roll, "up" is +x, so rotate_up tilts toward +x.
        r.rotate_up(90)
        self.assertVec(r.direction, [1, 0, 0])
        r.rotate_down(90)
        r.roll_left(90)
        self.assertVec(r.up, [0, 1, 0])

    def test_huge_coordinates_are_errors_and_huge_vectors_their_unit_vectors(self):
        r = self.r
        for call in (lambda: setattr(r, "position", [1e20, 0, 0]),
                     lambda: r.measure_distance([0, 1e20, 3], [0, 0, -1])):
            with self.assertRaises(beeview.InputError) as ctx:  # not an Embree abort
                call()
            self.assertEqual(str(ctx.exception), "position: must be within 1e9 m of the scene origin on every axis")
        self.assertVec(r.position, [0, 0, 3])
        r.direction = [1e200, 0, 0]
        self.assertVec(r.direction, [1, 0, 0])
        r.up = [0, 0, -1e300]
        self.assertVec(r.up, [0, 0, -1])
        self.assertAlmostEqual(r.measure_distance([0, 0, 3], [0, 0, -1e200]), 3.0, places=6)
        r.look_at([0, 1e-300, 0])
        self.assertVec(r.direction, [0, 0, -1])

    def test_straight_down_has_no_gimbal_lock(self):
        r = self.r
        r.direction = [0, -1, 0]
        self.assertVec(r.direction, [0, -1, 0])
        self.assertAlmostEqual(float(np.dot(r.up, r.direction)), 0.0, places=12)
        r.rotate_up(90)
        self.assertAlmostEqual(float(r.direction[1]), 0.0, places=12)


class Settings(unittest.TestCase):
    def test_quality_presets_and_sample_counts(self):
        r = beeview.Renderer(CANVAS)
        for quality, requested, traced in (("fast", 49, 49), ("balanced", 462, 441), ("accurate", 1024, 1024)):
            r.quality = quality
            self.assertEqual((r.num_samples, r.samples_traced), (requested, traced), quality)
        r.num_samples = 100
        self.assertEqual((r.num_samples, r.samples_traced), (100, 100))
        r.sampler = "vogel"
        self.assertEqual((r.sampler, r.samples_traced), ("vogel", 100))
        r.quality = "fast"  # a preset resets the count, keeps the sampler
        self.assertEqual((r.num_samples, r.sampler), (49, "vogel"))

    def test_image_sizes_follow_the_camera_settings(self):
        r = beeview.Renderer(CANVAS, num_samples=1)
        self.assertEqual(r.image_size(), (r.settings()["bee_height"], r.settings()["bee_width"]))
        h4, w4 = r.image_size()
        r.ommatidium_size = 8
        self.assertEqual(r.image_size(), (2 * h4, 2 * w4))
        r.mode = "pinhole"
        r.pinhole_width, r.pinhole_height = 120, 90
        self.assertEqual(r.image_size(), (90, 120))
        r.mode = "panoramic"
        r.panoramic_width, r.panoramic_hfov, r.panoramic_vfov = 400, 240, 90
        self.assertEqual((r.image_size(), r.panoramic_height), ((150, 400), 150))

    def test_acceptance_angle_applies_to_every_ommatidium(self):
        r = canvas()
        sharp = r.render_agent()["color"].copy()
        r.acceptance_angle = 10.0
        self.assertEqual(r.acceptance_angle, 10.0)
        blurred = r.render_agent()["color"]
        self.assertGreater(np.abs(sharp - blurred).max(), 0.05)  # a wider cone blurs the canvas' edges
        self.assertIsNone(beeview.Renderer(CANVAS, eye=EYE_FILE, acceptance_rule="local").acceptance_angle)
        grid = [[a, e] for a in (0, 10, 20, 35) for e in (0, 10, 25)]  # uneven spacing: the local rule varies
        local = beeview.Renderer(CANVAS, eye=grid, acceptance_rule="local")
        self.assertIsNone(local.acceptance_angle)
        self.assertEqual(beeview.Renderer(CANVAS, eye=grid).acceptance_angle, 2.6)

    def test_settings_dict_matches_the_properties(self):
        r = canvas(mode="pinhole", pinhole_fov=70, panoramic_width=720)
        s = r.settings()
        for name in beeview.SETTINGS:
            value = getattr(r, name)
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(s[name], value, name)
            else:
                self.assertEqual(s[name], value, name)
        self.assertEqual(s["panoramic_height"], 360)
        self.assertIn(s["kernel"], ("avx512", "generic"))

    def test_scene_bounds_and_measure_distance(self):
        r = canvas()
        lo, hi = r.scene_bounds()
        np.testing.assert_array_equal(lo, [-1, -1, 0])
        np.testing.assert_array_equal(hi, [1, 1, 0])
        self.assertAlmostEqual(r.measure_distance([0.5, 0.5, 3], [0, 0, -2]), 3.0, places=6)
        self.assertAlmostEqual(r.measure_distance([0, 0, 3], [1, 0, -6]), 3 * np.sqrt(37) / 6, places=5)  # at x = 0.5
        self.assertIsNone(r.measure_distance([0, 0, 3], [0, 0, 1]))  # away from the canvas
        self.assertIsNone(r.measure_distance([5, 0, 3], [0, 0, -1]))  # beside it


class ApiCoverage(unittest.TestCase):
    def test_every_public_name_is_used_by_a_test(self):
        here = os.path.dirname(os.path.abspath(__file__))
        sources = ""
        for f in sorted(os.listdir(here)):
            if f.endswith(".py"):
                with open(os.path.join(here, f)) as src:
                    sources += src.read()
        # (the set_<setting> methods are covered by test_every_setting_has_a_set_method)
        names = [n for n in dir(beeview.Renderer) if not n.startswith("__") and n[4:] not in beeview.SETTINGS]
        names += [n for n in beeview.__all__ if n not in ("eye", "geo", "season")]
        names += beeview.eye.__all__ + beeview.geo.__all__ + beeview.season.__all__
        names += [n for n in dir(beeview.season.Season) if not n.startswith("__")]
        names += [n for n in dir(beeview.geo.GeoReference) if not n.startswith("__")]
        untested = sorted({n for n in names if n not in sources.replace("test_every_public_name", "")})
        self.assertEqual(untested, [])

    def test_every_setting_has_a_set_method(self):
        r = canvas()
        values = {"mode": "panoramic", "quality": "accurate", "sampler": "square", "num_samples": 36,
                  "acceptance_angle": 3.5, "ommatidium_size": 6, "pinhole_width": 33, "pinhole_height": 22,
                  "pinhole_fov": 44.0, "panoramic_width": 180, "panoramic_hfov": 200.0, "panoramic_vfov": 100.0,
                  "background": (0.0, 0.5, 1.0), "texture_filter": "nearest", "position": [1.0, 2.0, 3.0],
                  "up": [0.0, 0.0, 1.0], "direction": [0.0, 1.0, 0.0]}
        self.assertEqual(sorted(values), sorted(beeview.SETTINGS))
        for name, value in values.items():
            getattr(r, "set_" + name)(value)
        for name, value in values.items():
            if name == "up":  # the up hint; the camera's up is orthogonal to its direction
                np.testing.assert_allclose(r.up, [0, 0, 1], atol=1e-12)
            elif name in ("position", "direction"):
                np.testing.assert_allclose(getattr(r, name), value, atol=1e-12)
            else:
                self.assertEqual(getattr(r, name), value, name)

    def test_mode_constants_of_the_thesis_api(self):
        R = beeview.Renderer
        self.assertEqual((R.BEE, R.BeeEye, R.PANORAMIC, R.Panoramic, R.PINHOLE, R.Pinhole),
                         ("bee", "bee", "panoramic", "panoramic", "pinhole", "pinhole"))

    def test_version_is_the_command_lines(self):
        self.assertEqual(cli_ok("--version").strip(), "beeview " + beeview.__version__)

    def test_cpp_timing_loop_of_the_overhead_benchmark(self):
        r = canvas()
        self.assertGreater(r._time_agent_renders_cpp(3), 0.0)
        with self.assertRaisesRegex(ValueError, "^count: must be at least 1$"):
            r._time_agent_renders_cpp(0)



if __name__ == "__main__":
    unittest.main()
