"""beeview.Renderer's output: images and agent arrays of every camera, and the
same views rendered by the command line."""

import os
import shutil
import unittest

import numpy as np

import beeview
from bvtest import CANVAS, DEMO_TRIANGLES, TempDirTest, canvas, cli_ok, read_ppm


class Rendering(unittest.TestCase):
    def test_bee_pinhole_and_panoramic_shapes_and_dtypes(self):
        r = canvas(pinhole_width=64, pinhole_height=48, panoramic_width=90)
        bee = r.render()
        self.assertEqual((bee.dtype, bee.shape), (np.uint8, (*r.image_size(), 3)))
        r.mode = "pinhole"
        self.assertEqual(r.render().shape, (48, 64, 3))
        r.mode = "panoramic"
        pano = r.render(dtype=np.float32)
        self.assertEqual((pano.dtype, pano.shape), (np.float32, (45, 90, 3)))
        self.assertTrue(pano.flags.writeable and pano.flags.c_contiguous)

    def test_uint8_is_the_rounded_float_image(self):
        r = canvas(mode="pinhole", pinhole_width=80, pinhole_height=60)
        f = r.render(dtype="float32")
        b = r.render()
        np.testing.assert_array_equal(b, np.round(np.clip(f, 0, 1) * 255).astype(np.uint8))
        # The canvas fills the middle; the corners see the background (0.62, 0.76, 0.94).
        np.testing.assert_allclose(f[0, 0], [0.62, 0.76, 0.94], atol=1e-6)
        self.assertGreater(np.abs(f[30, 40] - f[0, 0]).max(), 0.05)

    def test_render_agent_arrays(self):
        r = canvas()
        a = r.render_agent()
        n = r.settings()["ommatidia"]
        self.assertEqual(sorted(a), ["azimuth", "color", "dir", "elevation", "eye", "index"])
        self.assertEqual((a["dir"].dtype, a["dir"].shape), (np.float64, (n, 3)))
        self.assertEqual((a["color"].dtype, a["color"].shape), (np.float32, (n, 3)))
        for key, dtype in (("eye", np.uint8), ("index", np.int32), ("azimuth", np.float64), ("elevation", np.float64)):
            self.assertEqual((a[key].dtype, a[key].shape), (dtype, (n,)), key)
            self.assertFalse(a[key].flags.writeable, key)  # shared by every call
        self.assertEqual((int(a["eye"][0]), int(a["eye"][-1])), (0, 1))  # left eye, then right
        np.testing.assert_array_equal(a["index"][: n // 2], np.arange(n // 2))
        # The colours are not copied: the array owns the C++ buffer.
        self.assertFalse(a["color"].flags.owndata)
        self.assertIsNotNone(a["color"].base)
        b = r.render_agent()
        self.assertIs(a["azimuth"], b["azimuth"])
        np.testing.assert_array_equal(a["color"], b["color"])  # deterministic
        # Frontal ommatidia see the canvas, not the background.
        front = np.where((np.abs(a["azimuth"]) < 5) & (np.abs(a["elevation"]) < 5))[0]
        self.assertGreater(len(front), 4)
        self.assertGreater(np.abs(a["color"][front] - np.float32([0.62, 0.76, 0.94])).max(axis=1).min(), 0.05)

    def test_render_agent_directions_are_the_axes_turned_by_the_pose(self):
        # dir: each ommatidium's (azimuth, elevation) direction in the camera frame,
        # (cos e sin a, sin e, -cos e cos a), turned into the world by the pose; unit length.
        def camera_dirs(a):
            az, el = np.radians(a["azimuth"]), np.radians(a["elevation"])
            return np.stack([np.cos(el) * np.sin(az), np.sin(el), -np.cos(el) * np.cos(az)], axis=1)

        def look_rotation(forward):  # camera -> world: columns right, up, backward (+y the up hint)
            f = np.asarray(forward, float) / np.linalg.norm(forward)
            right = np.cross(f, [0, 1, 0])
            right /= np.linalg.norm(right)
            return np.stack([right, np.cross(right, f), -f], axis=1)

        r = beeview.Renderer(CANVAS, num_samples=1)  # at the origin, looking along -z
        a = r.render_agent()
        np.testing.assert_allclose(np.linalg.norm(a["dir"], axis=1), 1, atol=1e-12)
        np.testing.assert_allclose(a["dir"], camera_dirs(a), atol=1e-6)
        forward = [0.6, -0.3, 0.74]
        r.look_at(forward)
        b = r.render_agent()
        rotation = look_rotation(forward)
        np.testing.assert_allclose(b["dir"][0], rotation @ camera_dirs(b)[0], atol=1e-6)  # the first ommatidium
        np.testing.assert_allclose(b["dir"], camera_dirs(b) @ rotation.T, atol=1e-6)
        np.testing.assert_allclose(np.linalg.norm(b["dir"], axis=1), 1, atol=1e-12)

    def test_render_agent_uses_the_bee_eye_in_every_mode(self):
        r = canvas()
        bee = r.render_agent()["color"]
        r.mode = "pinhole"
        np.testing.assert_array_equal(r.render_agent()["color"], bee)

    def test_turning_changes_what_the_bee_sees(self):
        r = canvas()
        a = r.render_agent()
        front = (np.abs(a["azimuth"]) < 10) & (np.abs(a["elevation"]) < 10)
        sky = np.float32([0.62, 0.76, 0.94])
        self.assertGreater(np.abs(a["color"][front] - sky).max(axis=1).min(), 0.05)  # the canvas ahead
        r.rotate_left(180)  # the canvas is now behind the bee: the frontal ommatidia see the background
        np.testing.assert_allclose(r.render_agent()["color"][front], np.broadcast_to(sky, (front.sum(), 3)), atol=1e-6)


class MatchesTheCommandLine(TempDirTest):
    """The same view from Python and from `beeview render` gives identical pixels."""

    VIEW = ["--scene", CANVAS, "--position", "0.3,0.2,2.5", "--look-at", "0,0.1,0"]
    BEE = ["--samples", "16"]  # bee-camera options: an error with the other cameras

    def python_view(self, **settings):
        r = beeview.Renderer(CANVAS, num_samples=16, position=[0.3, 0.2, 2.5], **settings)
        r.look_at([0, 0.1, 0])
        return r

    def test_bee_view_and_agent_output(self):
        cli_ok("render", *self.VIEW, *self.BEE, "-o", self.path("bee.ppm"), "--agent", self.path("agent.npy"))
        r = self.python_view()
        np.testing.assert_array_equal(r.render(), read_ppm(self.path("bee.ppm")))
        cli = np.load(self.path("agent.npy"))  # eye, index, azimuth, elevation, r, g, b, dir_x, dir_y, dir_z
        a = r.render_agent()
        np.testing.assert_array_equal(cli[:, 0], a["eye"])
        np.testing.assert_array_equal(cli[:, 1], a["index"])
        np.testing.assert_array_equal(cli[:, 2], a["azimuth"])
        np.testing.assert_array_equal(cli[:, 3], a["elevation"])
        np.testing.assert_array_equal(cli[:, 4:7], a["color"].astype(np.float64))
        np.testing.assert_array_equal(cli[:, 7:10], a["dir"])

    def test_ply_scene_renders_as_the_same_scene_in_obj(self):
        # The test canvas as a PLY (texture named by a TextureFile comment), with the
        # two triangles tinyobjloader makes of the OBJ's quad: the same bee view.
        shutil.copy(os.path.join(os.path.dirname(CANVAS), "test_image.ppm"), self.path("canvas.ppm"))
        with open(self.path("canvas.ply"), "w") as f:
            f.write("ply\nformat ascii 1.0\ncomment TextureFile canvas.ppm\nelement vertex 4\nproperty float x\n"
                    "property float y\nproperty float z\nproperty float s\nproperty float t\nelement face 2\n"
                    "property list uchar int vertex_indices\nend_header\n1 -1 0 0.0001 0.0001\n1 1 0 0.9999 0.0001\n"
                    "-1 -1 0 0.0001 0.9999\n-1 1 0 0.9999 0.9999\n3 0 1 3\n3 0 3 2\n")
        ply = beeview.Renderer(self.path("canvas.ply"), num_samples=16, position=[0.3, 0.2, 2.5])
        ply.look_at([0, 0.1, 0])
        self.assertEqual(ply.settings()["scene"], self.path("canvas.ply"))
        np.testing.assert_array_equal(ply.render(), self.python_view().render())

    def test_pinhole_and_panoramic(self):
        cli_ok("render", *self.VIEW, "--camera", "pinhole", "--width", "96", "--height", "64", "--vfov", "70",
               "-o", self.path("pin.ppm"))
        cli_ok("render", *self.VIEW, "--camera", "panoramic", "--width", "240", "--hfov", "300", "--vfov", "120",
               "-o", self.path("pano.ppm"))
        r = self.python_view(mode="pinhole", pinhole_width=96, pinhole_height=64, pinhole_fov=70)
        np.testing.assert_array_equal(r.render(), read_ppm(self.path("pin.ppm")))
        r.mode = "panoramic"
        r.panoramic_width, r.panoramic_hfov, r.panoramic_vfov = 240, 300, 120
        np.testing.assert_array_equal(r.render(), read_ppm(self.path("pano.ppm")))

    def test_default_view_of_the_demo_terrain(self):
        cli_ok("render", "--demo-triangles", DEMO_TRIANGLES, "--quality", "fast", "-o", self.path("demo.ppm"))
        r = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, quality="fast")
        img = r.render()
        np.testing.assert_array_equal(img, read_ppm(self.path("demo.ppm")))
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 1000)  # a textured view, not a flat colour

    def test_load_options_effects_skydome_axes_and_texture_filter(self):
        effects = self.path("haze.effects.json")
        with open(effects, "w") as f:
            f.write('{"haze": {"distance_m": 2.0}}')
        cli_ok("render", *self.VIEW, "--effects", effects, "--camera", "pinhole", "--width", "64", "--height", "48",
               "-o", self.path("haze.ppm"))
        cli_ok("render", *self.VIEW, "--axes", "z-up", "--texture-filter", "nearest", "--camera", "pinhole",
               "--width", "64", "--height", "48", "-o", self.path("zup.ppm"))
        hazy = self.python_view(effects=effects, mode="pinhole", pinhole_width=64, pinhole_height=48)
        np.testing.assert_array_equal(hazy.render(), read_ppm(self.path("haze.ppm")))
        plain = self.python_view(mode="pinhole", pinhole_width=64, pinhole_height=48)
        self.assertGreater(np.abs(plain.render().astype(int) - hazy.render()).max(), 20)  # the haze shows
        zup = beeview.Renderer(CANVAS, axes="z-up", num_samples=16, position=[0.3, 0.2, 2.5], texture_filter="nearest",
                               mode="pinhole", pinhole_width=64, pinhole_height=48)
        zup.look_at([0, 0.1, 0])
        self.assertEqual(zup.texture_filter, "nearest")
        np.testing.assert_array_equal(zup.render(), read_ppm(self.path("zup.ppm")))
        zup.texture_filter = "bilinear"
        self.assertEqual(zup.settings()["texture_filter"], "bilinear")
        # The demo terrain's skydome sidecar: skydome=False shows the background instead.
        with_sky = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, num_samples=1, mode="panoramic", panoramic_width=90)
        no_sky = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, num_samples=1, skydome=False, mode="panoramic",
                                  panoramic_width=90)
        np.testing.assert_array_equal(no_sky.render()[0, 0], [158, 194, 240])  # round(0.62, 0.76, 0.94 x 255)
        self.assertFalse(np.array_equal(with_sky.render()[0, 0], [158, 194, 240]))

    def test_write_image_writes_what_read_image_reads(self):
        r = self.python_view(mode="pinhole", pinhole_width=50, pinhole_height=40)
        img = r.render()
        beeview.write_image(img, self.path("view.png"))
        np.testing.assert_array_equal(beeview.read_image(self.path("view.png")), img)
        beeview.write_image(r.render(dtype="float32"), self.path("view_f.png"))
        np.testing.assert_array_equal(beeview.read_image(self.path("view_f.png")), img)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["view.png", "view_f.png"])  # no temporaries left



if __name__ == "__main__":
    unittest.main()
