"""beeview.eye: the zone routine, species files and borders from Python."""

import json
import os
import unittest

import numpy as np

import beeview
from bvtest import SOURCE_DIR, TempDirTest, cli_ok

PUBLISHED = os.path.join(SOURCE_DIR, "tests", "data", "ommatidia_reference_linear.csv")
SPECIES_DIR = os.path.join(SOURCE_DIR, "data", "species")
SEIDL = os.path.join(SOURCE_DIR, "data", "borders", "seidl1981_honeybee.csv")


class Generate(TempDirTest):
    def test_default_is_the_clean_honeybee_eye_of_the_command_line(self):
        dirs = beeview.eye.generate()
        self.assertEqual((dirs.dtype, dirs.shape), (np.float64, (5464, 2)))
        self.assertTrue(dirs.flags.c_contiguous)
        cli_ok("eye", "generate", "-o", self.path("eye.csv"))
        np.testing.assert_array_equal(dirs, np.loadtxt(self.path("eye.csv"), delimiter=","))  # %.17g: exact

    def test_every_border_and_profile_matches_the_command_line(self):
        for border in ("linear", "fritsch-carlson"):
            for profile in ("clean", "thesis"):
                with self.subTest(border=border, profile=profile):
                    out = self.path(f"{border}-{profile}.csv")
                    cli_ok("eye", "generate", "--border", border, "--profile", profile, "-o", out)
                    np.testing.assert_array_equal(beeview.eye.generate(border=border, profile=profile),
                                                  np.loadtxt(out, delimiter=","))

    def test_thesis_profile_reproduces_the_published_csv(self):
        dirs = beeview.eye.generate(profile="thesis")
        published = np.loadtxt(PUBLISHED, delimiter=",")
        self.assertEqual(dirs.shape, (5440, 2))
        self.assertLessEqual(np.abs(dirs - published).max(), 1e-9)

    def test_with_zones_gives_zone_and_row_per_ommatidium(self):
        d = beeview.eye.generate(with_zones=True)
        self.assertEqual(sorted(d), ["directions", "row", "zone"])
        zone, row, dirs = d["zone"], d["row"], d["directions"]
        self.assertEqual([int((zone == z).sum()) for z in (1, 2, 3, 4)], [2494, 2338, 350, 282])
        a, e = dirs[:, 0], dirs[:, 1]
        # Zones by quadrant (zone docs): 1 = (a >= 0, e >= 0), 2 = (a >= 0, e <= 0), 3 = (a <= 0, e <= 0), 4 = (a <= 0, e >= 0).
        self.assertTrue(np.all(a[zone <= 2] >= 0) and np.all(a[zone >= 3] <= 0))
        self.assertTrue(np.all(e[(zone == 1) | (zone == 4)] >= 0) and np.all(e[(zone == 2) | (zone == 3)] <= 0))
        self.assertTrue(np.all(np.sign(row[e != 0]) == np.sign(e[e != 0])))

    def test_another_species_from_its_file(self):
        path = self.path("wide.json")
        with open(os.path.join(SPECIES_DIR, "honeybee.json")) as f:
            species = json.load(f)
        species["name"] = "coarse bee"
        for key in ("h_min", "h_mid", "h_max"):  # twice the horizontal spacing
            species["interommatidial_deg"][key] *= 2
        with open(path, "w") as f:
            json.dump(species, f)
        coarse = beeview.eye.generate(species=path)
        self.assertLess(len(coarse), 0.6 * 5464)
        cli_ok("eye", "generate", "--species", path, "-o", self.path("coarse.csv"))
        np.testing.assert_array_equal(coarse, np.loadtxt(self.path("coarse.csv"), delimiter=","))


class SpeciesAndBorder(TempDirTest):
    def test_honeybee_constants(self):
        s = beeview.eye.load_species()
        self.assertEqual((s["h_min_deg"], s["h_mid_deg"], s["h_max_deg"], s["v_min_deg"], s["v_max_deg"]),
                         (2.4, 3.7, 4.6, 1.5, 4.5))
        self.assertEqual((s["acceptance_deg"], s["pole_guard_deg"]), (2.6, 88.9))
        self.assertEqual((s["lateral_outside_deg"], s["frontal_outside_deg"]), (300.0, -200.0))
        self.assertEqual(s["lateral"].shape[1], 2)
        self.assertTrue(np.all(np.diff(s["lateral"][:, 0]) > 0))  # sorted by elevation
        file = beeview.eye.load_species(os.path.join(SPECIES_DIR, "honeybee.json"))
        for key in ("h_min_deg", "v_max_deg", "acceptance_deg"):
            self.assertEqual(file[key], s[key], key)
        np.testing.assert_array_equal(file["lateral"], s["lateral"])

    def test_border_table_replaces_the_species_border(self):
        s = beeview.eye.load_species(border_table=SEIDL)
        table = np.genfromtxt(SEIDL, delimiter=",", skip_header=1)
        lateral = table[~np.isnan(table[:, 0])][:, :2]
        np.testing.assert_array_equal(s["lateral"], lateral[np.argsort(lateral[:, 0])])

    def test_border_passes_through_the_table_and_matches_the_command_line(self):
        s = beeview.eye.load_species()
        for side in ("lateral", "frontal"):
            for method in ("linear", "fritsch-carlson"):
                with self.subTest(side=side, method=method):
                    e, a = s[side][:, 0], s[side][:, 1]
                    np.testing.assert_allclose(beeview.eye.border(e, side=side, method=method), a, atol=1e-12)
        out = cli_ok("eye", "border", "--from", "-80", "--to", "80", "--step", "2.5", "--border", "fritsch-carlson")
        table = np.loadtxt(out.splitlines()[1:], delimiter=",")
        for col, side in ((1, "lateral"), (2, "frontal")):
            np.testing.assert_allclose(beeview.eye.border(table[:, 0], side=side, method="fritsch-carlson"),
                                       table[:, col], rtol=0, atol=1e-12)

    def test_linear_border_interpolates_linearly_between_points(self):
        s = beeview.eye.load_species()
        (e0, a0), (e1, a1) = s["lateral"][3], s["lateral"][4]
        mid = beeview.eye.border([(e0 + e1) / 2], method="linear")
        self.assertAlmostEqual(float(mid[0]), (a0 + a1) / 2, places=12)
        grid = beeview.eye.border(np.array([[0.0, 10.0], [20.0, 30.0]]))
        self.assertEqual(grid.shape, (2, 2))  # any shape in, the same shape out

    def test_fitted_border_stays_near_the_table(self):
        s = beeview.eye.load_species()
        e, a = s["lateral"][:, 0], s["lateral"][:, 1]
        fitted = beeview.eye.border(e, method="fitted")
        self.assertLess(np.sqrt(np.mean((fitted - a) ** 2)), 10.0)  # a smooth fit, not an interpolant
        self.assertGreater(np.abs(fitted - a).max(), 1e-6)

    def test_load_ommatidia_reads_a_csv(self):
        dirs = beeview.eye.load_ommatidia(PUBLISHED)
        np.testing.assert_array_equal(dirs, np.loadtxt(PUBLISHED, delimiter=","))


class EyeErrors(TempDirTest):
    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)

    def test_bad_files_and_values_raise_with_file_line_and_field(self):
        csv = self.write("eye.csv", "0,0\n3.7,nan\n")
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.eye.load_ommatidia(csv)
        e = ctx.exception
        self.assertEqual((e.file, e.line, e.field), (csv, 2, "elevation"))
        self.assertEqual(str(e), f"{csv}:2: elevation: not a finite number: 'nan'")
        with self.assertRaises(beeview.InputError) as ctx:
            beeview.eye.generate(species=self.write("s.json", '{"name": "x"}'))
        self.assertEqual(str(ctx.exception), self.path("s.json") + ":1: interommatidial_deg: missing (required "
                         "object {h_min, h_mid, h_max, v_min, v_max})")
        self.assertEqual(ctx.exception.field, "interommatidial_deg")
        with self.assertRaises(ValueError) as ctx:
            beeview.eye.generate(border="cubic")
        self.assertEqual(str(ctx.exception), "unknown border method 'cubic' (expected linear, fritsch-carlson or fitted)")
        with self.assertRaisesRegex(ValueError, "^profile: must be 'clean' or 'thesis', not 'paper'$"):
            beeview.eye.generate(profile="paper")
        with self.assertRaisesRegex(ValueError, "^elevation_deg: element 1 is not finite$"):
            beeview.eye.border([0.0, float("nan")])
        with self.assertRaisesRegex(ValueError, "^side: must be 'lateral' or 'frontal', not 'top'$"):
            beeview.eye.border([0.0], side="top")


if __name__ == "__main__":
    unittest.main()
