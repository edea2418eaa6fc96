"""beeview.geo and the Renderer's georeferenced camera."""

import os
import unittest

import numpy as np

import beeview
from bvtest import CANVAS, DEMO_TRIANGLES, TempDirTest, cli_ok, read_ppm


def demo_georef_path():
    return os.path.splitext(beeview.demo_scene(DEMO_TRIANGLES))[0] + ".georef.json"


class GeoReference(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.g = beeview.geo.GeoReference.load(demo_georef_path())

    def test_the_demo_terrains_georeference(self):
        g = self.g
        self.assertEqual(g.origin, (50.8153, 8.8782, 245.0))
        self.assertEqual(g.radar, (50.8153, 8.8782, 245.0))
        np.testing.assert_allclose(g.up, [0, 1, 0], atol=1e-15)
        np.testing.assert_allclose(g.scene_from_lla(*g.origin), [0, 0, 0], atol=1e-8)

    def test_scene_and_wgs84_round_trip_and_axes(self):
        g = self.g
        p = g.scene_from_lla(50.8163, 8.8792, 255.0)  # ~111 m north, ~70 m east, 10 m up
        self.assertAlmostEqual(p[0], 70.43, delta=0.05)   # x east
        self.assertAlmostEqual(p[2], -111.22, delta=0.05)  # z south: north is -z
        self.assertAlmostEqual(p[1], 10.0, delta=0.01)    # up, less the Earth's curvature (mm)
        lat, lon, h = g.lla_from_scene(p)
        self.assertAlmostEqual(lat, 50.8163, places=10)
        self.assertAlmostEqual(lon, 8.8792, places=10)
        self.assertAlmostEqual(h, 255.0, places=6)

    def test_json_round_trip(self):
        g2 = beeview.geo.GeoReference.parse_json(self.g.to_json())
        self.assertEqual((g2.origin, g2.radar), (self.g.origin, self.g.radar))
        np.testing.assert_array_equal(g2.up, self.g.up)
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.geo.GeoReference.parse_json('{"origin": {"lat_deg": 50}}')
        self.assertTrue(str(ctx.exception).startswith("<string>:1: origin"), str(ctx.exception))

    def test_radar_positions_and_headings(self):
        g = self.g
        np.testing.assert_allclose(g.scene_from_radar(30, 40, 2), [30, 2, -40], atol=1e-3)
        np.testing.assert_allclose(g.direction_from_heading(90), [1, 0, 0], atol=1e-12)
        np.testing.assert_allclose(g.direction_from_heading(0, 30), [0, 0.5, -np.sqrt(3) / 2], atol=1e-12)
        self.assertAlmostEqual(g.heading_deg([-1, 0, 0]), 270.0, places=10)
        self.assertEqual(g.heading_deg([0, 0, -1]), 0.0)
        self.assertFalse(np.signbit(g.heading_deg([0, 0, -1])))  # +0, not -0
        self.assertIsNone(g.heading_deg([0, 1, 0]))  # straight up has no heading

    def test_utm_conversions_agree_with_geoconvert(self):
        # GeoConvert -u -p 4: 50.8153 8.8782 -> 32n 491419.4567 5629292.9464
        zone, e, n = beeview.geo.utm_from_lla(50.8153, 8.8782)
        self.assertEqual(zone, "32n")
        self.assertAlmostEqual(e, 491419.4567, places=3)
        self.assertAlmostEqual(n, 5629292.9464, places=3)
        lat, lon, h = beeview.geo.lla_from_utm("32n", 491419, 5629293, 250)
        self.assertAlmostEqual(lat, 50.81530047494, places=10)  # GeoConvert -p 6
        self.assertAlmostEqual(lon, 8.87819351534, places=10)
        self.assertEqual(h, 250)
        zone, e, n = beeview.geo.utm_from_lla(89.999, 8.8782)  # UPS near the pole
        self.assertEqual(zone, "n")
        self.assertAlmostEqual(e, 2000017.135, places=2)
        self.assertAlmostEqual(n, 1999890.306, places=2)


class RendererGeo(TempDirTest):
    @classmethod
    def setUpClass(cls):
        cls.r = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, quality="fast")

    def test_position_by_lla_utm_and_radar(self):
        r = self.r
        r.set_position_lla(50.8160, 8.8790, 252.0)
        lat, lon, h = r.position_lla
        self.assertAlmostEqual(lat, 50.8160, places=10)
        self.assertAlmostEqual(lon, 8.8790, places=10)
        self.assertAlmostEqual(h, 252.0, places=6)
        zone, e, n = beeview.geo.utm_from_lla(50.8160, 8.8790)
        at_lla = r.position.copy()
        r.set_position_utm(zone, e, n, 252.0)
        np.testing.assert_allclose(r.position, at_lla, atol=1e-6)
        r.set_position_radar(30, 40, 2)
        np.testing.assert_allclose(r.position, r.georef.scene_from_radar(30, 40, 2), atol=1e-9)
        r.set_position_radar(30, 40)  # no height: 5 m above the ground, as --at-radar x,y
        self.assertAlmostEqual(r.measure_distance(r.position, [0, -1, 0]), 5.0, places=4)
        r.place_above_ground(2.5)
        self.assertAlmostEqual(r.measure_distance(r.position, [0, -1, 0]), 2.5, places=4)

    def test_heading(self):
        r = self.r
        r.heading = 90
        np.testing.assert_allclose(r.direction, [1, 0, 0], atol=1e-12)
        self.assertAlmostEqual(r.heading, 90.0, places=10)
        r.rotate_left(45)
        self.assertAlmostEqual(r.heading, 45.0, places=10)
        r.heading = 0
        self.assertEqual(r.heading, 0.0)
        self.assertFalse(np.signbit(r.heading))

    def test_a_georeferenced_view_matches_the_command_line(self):
        out = self.path("geo.ppm")
        cli_ok("render", "--demo-triangles", DEMO_TRIANGLES, "--quality", "fast", "--at-lla", "50.8157,8.8786,255",
               "--heading", "135", "-o", out)
        r = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, quality="fast")
        r.set_position_lla(50.8157, 8.8786, 255)
        r.heading = 135
        np.testing.assert_array_equal(r.render(), read_ppm(out))

    def test_georef_argument_replaces_the_sidecar(self):
        path = self.path("canvas.georef.json")
        with open(path, "w") as f:
            f.write('{"origin": {"lat_deg": -33.9, "lon_deg": 18.4, "height_m": 10.0}}')
        r = beeview.Renderer(CANVAS, georef=path, num_samples=1)
        self.assertEqual(r.georef.origin, (-33.9, 18.4, 10.0))
        self.assertIsNone(r.georef.radar)
        r.set_position_lla(-33.9, 18.4, 13.0)
        np.testing.assert_allclose(r.position, [0, 3, 0], atol=1e-6)
        self.assertIsNone(beeview.Renderer(CANVAS, num_samples=1).georef)


class GeoErrors(TempDirTest):
    def test_bad_geo_input(self):
        r = beeview.Renderer(CANVAS, num_samples=1)
        for call, message in (
                (lambda: r.heading, "heading: needs a georeferenced scene (<scene>.georef.json or georef=)"),
                (lambda: r.set_position_radar(1, 2), "set_position_radar: needs a georeferenced scene "
                                                     "(<scene>.georef.json or georef=)"),
                (lambda: beeview.geo.utm_from_lla(float("nan"), 8), "lat_deg: must be a finite number"),
                (lambda: beeview.geo.lla_from_utm("32n", 5e5, float("inf")), "northing_m: must be a finite number")):
            with self.assertRaises(ValueError) as ctx:
                call()
            self.assertEqual(str(ctx.exception), message)
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.geo.lla_from_utm("99x", 5e5, 5e6)
        self.assertEqual(str(ctx.exception), "utm_zone: not a UTM zone like '32n': Zone 99 not in range [1, 60]")
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.geo.utm_from_lla(91, 8)
        self.assertEqual(str(ctx.exception), "point.lat_deg: must be a finite latitude in [-90, 90]")
        path = self.path("bad.georef.json")
        with open(path, "w") as f:
            f.write('{"origin": {"lat_deg": 95, "lon_deg": 8, "height_m": 0}}')
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.Renderer(CANVAS, georef=path)
        self.assertEqual(ctx.exception.file, path)
        r = beeview.Renderer(demo_triangles=DEMO_TRIANGLES, quality="fast")
        r.direction = [0, -1, 0]
        with self.assertRaises(ValueError) as ctx:
            r.heading
        self.assertEqual(str(ctx.exception), "heading: the camera looks straight up or down")
        with self.assertRaises(beeview.InputError) as ctx:
            r.place_above_ground(-1)
        # Named after the method and its argument, not a library field.
        self.assertEqual(str(ctx.exception), "place_above_ground(height_m): must be a finite height >= 0 m")
        with self.assertRaises(ValueError) as ctx:
            r.set_position_lla(95, 8.8, 250)
        self.assertEqual(str(ctx.exception),
                         "set_position_lla: lat_deg must be a finite latitude in [-90, 90], got 95.0")


if __name__ == "__main__":
    unittest.main()


class FieldSite(TempDirTest):
    """Renderer(dem=, ortho=): a field site from rasters, placed in its own CRS."""

    def test_a_dem_and_orthophoto_render_as_the_command_line_and_set_position_crs_places_the_bee(self):
        cli_ok("demo-site", "--dem-size", "40", "--post-m", "2", "--out", "site", cwd=self.tmp)
        dem, ortho = os.path.join(self.tmp, "site", "dem.tif"), os.path.join(self.tmp, "site", "ortho.tif")
        r = beeview.Renderer(dem=dem, ortho=ortho, num_samples=4)
        self.assertTrue(r.settings()["georeferenced"])
        # The DEM's centre post (20, 20) is the scene origin: (491421, 5629289) in EPSG:25832 for 40 posts
        # of 2 m around (491420, 5629290). The place is 9 m east and 9 m south of it (+z is south),
        # up to the UTM grid's convergence and scale here (a few cm).
        r.set_position_crs("EPSG:25832", 491430, 5629280, None)  # 5 m above the ground
        self.assertAlmostEqual(r.position[0], 9.0, delta=0.05)
        self.assertAlmostEqual(r.position[2], 9.0, delta=0.05)
        self.assertAlmostEqual(r.measure_distance(r.position, [0, -1, 0]), 5.0, places=4)
        # The same place as latitude/longitude gives the same position.
        lat, lon, h = r.position_lla
        r2 = beeview.Renderer(dem=dem, ortho=ortho, num_samples=4)
        r2.set_position_lla(lat, lon, h)
        np.testing.assert_allclose(r2.position, r.position, atol=1e-6)
        # The picture equals the command line's at the same place.
        cli_ok("render", "--dem", dem, "--ortho", ortho, "--at-crs", "EPSG:25832,491430,5629280", "--samples", "4",
               "-o", "cli.ppm", cwd=self.tmp)
        np.testing.assert_array_equal(r.render(), read_ppm(os.path.join(self.tmp, "cli.ppm")))

    def test_ortho_without_dem_and_dem_with_scene_are_errors(self):
        with self.assertRaisesRegex(beeview.InputError, "--ortho: drapes an orthophoto on a DEM: it needs --dem"):
            beeview.Renderer(ortho=CANVAS)
        with self.assertRaisesRegex(beeview.InputError, "--dem: is the scene"):
            beeview.Renderer(CANVAS, dem=CANVAS)
