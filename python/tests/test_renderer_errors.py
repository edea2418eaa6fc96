"""beeview.Renderer's errors (bad values, wrong types, bad input files) and
its use from several threads."""

import os
import shutil
import threading
import time
import unittest
import unittest.mock
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import beeview
from bvtest import BAD_INPUTS, CANVAS, TempDirTest, canvas


def in_threads(fn, args):
    """fn(arg) for every arg, each in its own thread at once; results in order (a thread's exception is raised)."""
    args = list(args)
    with ThreadPoolExecutor(max_workers=len(args)) as pool:
        return list(pool.map(fn, args))


class RendererErrors(TempDirTest):
    def assertInputError(self, expected_message, fn, *args, **kwargs):
        with self.assertRaises(beeview.InputError) as ctx:
            fn(*args, **kwargs)
        self.assertEqual(str(ctx.exception), expected_message)
        return ctx.exception

    def test_bad_values_raise_value_errors_naming_the_setting(self):
        r = canvas()
        cases = [
            ("position", [0, float("nan"), 0], "position: must be three finite numbers"),
            ("position", [1, 2], "position: expects three numbers x, y, z"),
            ("direction", [0, 0, 0], "direction: must not be the zero vector"),
            ("up", [0, 0, 0], "up: must not be the zero vector"),
            ("mode", "fisheye", "mode: must be 'bee', 'panoramic' or 'pinhole', not 'fisheye'"),
            ("quality", "best", "quality: must be 'fast', 'balanced' or 'accurate', not 'best'"),
            ("sampler", "grid", "sampler: must be 'disk', 'square' or 'vogel', not 'grid'"),
            ("num_samples", 0, "num_samples: must be in [1, 100000]"),
            ("acceptance_angle", float("nan"), "acceptance_angle: must be in (0, 180) degrees"),
            ("acceptance_angle", 180, "acceptance_angle: must be in (0, 180) degrees"),
            ("ommatidium_size", 0, "ommatidium_size: must be in [1, 64] pixels"),
            ("pinhole_width", 0, "pinhole_width: must be at least 1 pixel"),
            ("pinhole_fov", 180, "pinhole_fov: must be in (0, 180) degrees"),
            ("panoramic_hfov", float("inf"), "panoramic_hfov: must be in (0, 360] degrees"),
            ("panoramic_vfov", 0, "panoramic_vfov: must be in (0, 180] degrees"),
            ("background", [0, 2, 0], "background: components must be in [0, 1]"),
        ]
        before = r.settings()
        for name, value, message in cases:
            with self.subTest(name=name, value=value):
                with self.assertRaises(ValueError) as ctx:
                    setattr(r, name, value)
                self.assertEqual(str(ctx.exception), message)
        after = r.settings()
        for key in before:  # a rejected value changes nothing
            np.testing.assert_array_equal(np.asarray(after[key]), np.asarray(before[key]), key)
        for call, message in ((lambda: r.rotate_left(float("nan")), "degrees: must be a finite number"),
                              (lambda: r.look_at(r.position), "look_at: the target is the camera position"),
                              (lambda: r.measure_distance([0, 0, 0], [0, 0, 0]), "dir: must not be the zero vector"),
                              (lambda: r.render(dtype="float64"), "dtype: must be numpy.uint8 or numpy.float32"),
                              (lambda: r.set_position_lla(50, 8, 100),
                               "set_position_lla: needs a georeferenced scene (<scene>.georef.json or georef=)")):
            with self.assertRaises(ValueError) as ctx:
                call()
            self.assertEqual(str(ctx.exception), message)

    def test_wrong_types_and_ranges_name_the_setting(self):
        r = canvas()
        for name, value, message in (
                ("num_samples", 2 ** 40, "num_samples: expects an int in [1, 100000], not int (1099511627776)"),
                ("num_samples", 5.0, "num_samples: expects an int in [1, 100000], not float (5.0)"),
                ("mode", None, "mode: expects a str, not NoneType (None)"),
                ("pinhole_fov", "wide", "pinhole_fov: expects a number of degrees, not str ('wide')")):
            with self.assertRaises(TypeError) as ctx:
                setattr(r, name, value)
            self.assertEqual(str(ctx.exception), message)
        with self.assertRaises(ValueError) as ctx:
            r.texture_filter = "cubic"
        self.assertTrue(str(ctx.exception).startswith("texture_filter: "), str(ctx.exception))
        for call, error, message in (
                (lambda: beeview.Renderer(demo_triangles=3000), ValueError, "demo_triangles: must be in [10000, 50000000]"),
                (lambda: beeview.Renderer(demo_triangles=2 ** 70), ValueError, "demo_triangles: must be in [10000, 50000000]"),
                (lambda: beeview.Renderer(demo_triangles=1e5), TypeError, "demo_triangles: expects an int, not float"),
                (lambda: beeview.demo_scene(3000), ValueError, "triangles: must be in [10000, 50000000]"),
                (lambda: beeview.Renderer(CANVAS, texture_filter=0), TypeError, "texture_filter: expects a str, not int"),
                (lambda: beeview.Renderer(CANVAS, eye=np.zeros((0, 2))), ValueError, "eye: the array has no rows")):
            with self.assertRaises(error) as ctx:
                call()
            self.assertEqual(str(ctx.exception), message)

    def test_read_image_spreads_grey_to_rgb(self):
        path = self.path("grey.pgm")
        with open(path, "wb") as f:
            f.write(b"P5\n3 2\n255\n" + bytes([0, 1, 2, 3, 4, 5]))
        img = beeview.read_image(path)
        self.assertEqual(img.shape, (2, 3, 3))
        np.testing.assert_array_equal(img[..., 0], [[0, 1, 2], [3, 4, 5]])
        np.testing.assert_array_equal(img[..., 1], img[..., 0])
        np.testing.assert_array_equal(img[..., 2], img[..., 0])

    def test_missing_and_malformed_files_raise_input_error_with_file_line_and_field(self):
        e = self.assertInputError(f"{self.path('nope.obj')}: no such scene file",
                                  beeview.Renderer, self.path("nope.obj"))
        self.assertEqual((e.file, e.line, e.field), (self.path("nope.obj"), 0, ""))
        with self.assertRaisesRegex(ValueError, "eye: expects an array of shape \\(N, 2\\)"):
            beeview.Renderer(CANVAS, eye=np.zeros((4, 3)))
        with self.assertRaisesRegex(TypeError, "scene: expects a path"):
            beeview.Renderer(42)

    def test_the_bad_input_corpus_gives_the_command_lines_exact_errors(self):
        """Every `render` / `eye generate` case of tests/bad_inputs, through Python."""
        count = 0
        for case in sorted(os.listdir(BAD_INPUTS)):
            folder = os.path.join(BAD_INPUTS, case)
            if not os.path.isdir(folder):
                continue
            with open(os.path.join(folder, "command")) as f:
                command = f.read().split()
            with open(os.path.join(folder, "expect")) as f:
                expect = f.readline().strip()
            if command[:1] == ["render"] and "--at-crs" in command:
                continue  # a command-line place; Python's set_position_crs is tested in test_geo.FieldSite
            if command[:1] == ["render"]:
                arg = lambda name: command[command.index(name) + 1] if name in command else None  # noqa: E731
                eye = command[command.index("--eye") + 1] if "--eye" in command else None
                eye = command[command.index("--eye-file") + 1] if "--eye-file" in command else eye
                dem, ortho = arg("--dem"), arg("--ortho")
                scene = arg("--scene") or (None if dem else "quad.obj")
                camera = arg("--gltf-camera")
                call = lambda: beeview.Renderer(scene, eye=eye, num_samples=4, gltf_camera=camera,  # noqa: E731
                                                dem=dem, ortho=ortho)
            elif command[:2] == ["eye", "generate"]:
                kwargs = {"species": "species.json"} if "--species" in command else {"border_table": "border.csv"}
                call = lambda: beeview.eye.generate(**kwargs)  # noqa: E731
            else:
                continue  # flight: not part of the Python API
            work = self.path(case)
            shutil.copytree(folder, work)
            cwd = os.getcwd()
            os.chdir(work)
            try:
                with self.subTest(case=case):
                    with self.assertRaises(beeview.InputError) as ctx:
                        call()
                    # The first line (OIIO appends its own lines for a broken PNG, as on the command line).
                    self.assertEqual(str(ctx.exception).split("\n")[0], expect)
            finally:
                os.chdir(cwd)
            count += 1
        self.assertGreaterEqual(count, 35)


class Threads(unittest.TestCase):
    def test_two_renderers_in_two_threads_give_the_sequential_results(self):
        views = [([0.3, 0.2, 2.5], [0, 0, 0]), ([-0.5, 0.1, 2.0], [0.2, -0.1, 0])]
        renderers = []
        for position, target in views:
            r = beeview.Renderer(CANVAS, num_samples=16, position=position)
            r.look_at(target)
            renderers.append(r)
        sequential = [r.render_agent()["color"] for r in renderers]
        results = in_threads(lambda r: [r.render_agent()["color"] for _ in range(5)], renderers)
        for i in range(2):
            for colours in results[i]:
                np.testing.assert_array_equal(colours, sequential[i])
        self.assertGreater(np.abs(sequential[0] - sequential[1]).max(), 0.01)  # two different views

    @staticmethod
    def longest_pause_while(work):
        """Longest gap (s) between iterations of a Python loop while work() runs in another thread."""
        done = threading.Event()
        longest, last = 0.0, time.perf_counter()
        t = threading.Thread(target=lambda: (work(), done.set()))
        t.start()
        while not done.is_set():
            now = time.perf_counter()
            longest, last = max(longest, now - last), now
        t.join()
        return longest

    def test_rendering_releases_the_gil(self):
        r = beeview.Renderer(CANVAS, num_samples=20000, position=[0, 0, 3])
        t0 = time.perf_counter()
        r.render_agent()
        one = time.perf_counter() - t0
        self.assertGreater(one, 0.1)  # long enough to tell a held GIL from switch intervals
        # A held GIL would stall this loop for the whole render; released, only
        # for switch intervals (5 ms) and the short Python parts.
        self.assertLess(self.longest_pause_while(r.render_agent), 0.25 * one)
        r.mode = "pinhole"
        self.assertLess(self.longest_pause_while(r.render), 0.25 * one)

    def test_a_setter_waiting_for_a_render_does_not_stall_other_threads(self):
        r = beeview.Renderer(CANVAS, num_samples=20000, position=[0, 0, 3])
        started = threading.Event()

        def render_then_set():
            started.set()
            r.render_agent()

        def setter():  # waits for the render above (same renderer), with the GIL released
            started.wait()
            time.sleep(0.02)
            r.pinhole_fov = 60
            r.position = [0, 0, 2]

        worker = threading.Thread(target=render_then_set)
        t0 = time.perf_counter()
        worker.start()
        pause = self.longest_pause_while(setter)
        worker.join()
        total = time.perf_counter() - t0
        self.assertEqual((r.pinhole_fov, list(r.position)), (60.0, [0.0, 0.0, 2.0]))
        self.assertGreater(total, 0.1)
        self.assertLess(pause, 0.25 * total)

    def test_threads_writing_one_file_or_building_one_demo_scene_do_not_collide(self):
        with TempDirTest.scratch() as tmp:
            img = np.zeros((20, 30, 3), np.uint8)

            def write(k):
                for _ in range(5):
                    beeview.write_image(img + k, os.path.join(tmp, "same.png"))

            in_threads(write, range(3))
            self.assertEqual(os.listdir(tmp), ["same.png"])  # no temporaries left
            self.assertIn(int(beeview.read_image(os.path.join(tmp, "same.png"))[0, 0, 0]), (0, 1, 2))
            with unittest.mock.patch.dict(os.environ, {"BEEVIEW_CACHE_DIR": os.path.join(tmp, "cache")}):
                paths = in_threads(lambda _: beeview.demo_scene(10_000), range(4))
            self.assertEqual(len(set(paths)), 1)
            self.assertEqual(os.listdir(os.path.join(tmp, "cache")), ["demo-scene-v3-10000"])
            self.assertFalse([f for f in os.listdir(os.path.dirname(paths[0])) if ".tmp-" in f])


if __name__ == "__main__":
    unittest.main()
