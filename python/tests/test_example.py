"""python/examples/thesis_snippet.py runs and writes its images; the
installed package imports and renders outside the build tree."""

import os
import subprocess
import sys
import unittest

import numpy as np

import beeview
from bvtest import DEMO_TRIANGLES, SOURCE_DIR, TempDirTest

EXAMPLE = os.path.join(SOURCE_DIR, "python", "examples", "thesis_snippet.py")


class Example(TempDirTest):
    def test_thesis_snippet_writes_its_pngs_and_prints_the_agents_path(self):
        out = self.path("out")
        env = dict(os.environ, MPLBACKEND="Agg")
        p = subprocess.run([sys.executable, EXAMPLE, "--out-dir", out, "--demo-triangles", str(DEMO_TRIANGLES)],
                           capture_output=True, text=True, env=env, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        bee = beeview.read_image(os.path.join(out, "beeview.png"))
        pinhole = beeview.read_image(os.path.join(out, "pinhole.png"))
        self.assertEqual(bee.shape, (524, 452, 3))
        self.assertEqual(pinhole.shape, (400, 500, 3))
        self.assertGreater(len(np.unique(pinhole.reshape(-1, 3), axis=0)), 1000)  # the terrain, not a flat colour
        self.assertGreater(os.path.getsize(os.path.join(out, "bee_view_figure.png")), 10_000)
        lines = p.stdout.splitlines()
        start = lines.index("step,x_m,z_m,height_m,heading_deg,turn_deg")
        rows = np.array([[float(v) for v in line.split(",")] for line in lines[start + 1:]])
        self.assertEqual(rows.shape, (50, 6))
        np.testing.assert_array_equal(rows[:, 0], np.arange(1, 51))
        steps = np.hypot(np.diff(rows[:, 1]), np.diff(rows[:, 2]))
        np.testing.assert_allclose(steps, 0.5, atol=0.002)  # 0.5 m per step (printed to mm)
        self.assertTrue(np.all(np.abs(rows[:, 5]) <= 15.0))  # turns are clamped
        self.assertTrue(np.all((rows[:, 4] >= 0) & (rows[:, 4] < 360)))

    def test_cmake_install_gives_an_importable_package(self):
        build = os.path.dirname(os.path.dirname(beeview.__file__))  # <build>/python
        prefix = self.path("prefix")
        p = subprocess.run(["cmake", "--install", os.path.dirname(build), "--prefix", prefix],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        v = sys.version_info
        site = os.path.join(prefix, "lib", f"python{v.major}.{v.minor}", "dist-packages")
        self.assertTrue(os.path.isfile(os.path.join(site, "beeview", "__init__.py")))
        self.assertTrue(os.path.isfile(os.path.join(prefix, "bin", "beeview")))
        code = ("import beeview, numpy; "
                "assert beeview.__file__.startswith(%r), beeview.__file__; "
                "print(beeview.eye.generate().shape)" % site)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONPATH"] = site
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=self.tmp,
                           timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), "(5464, 2)")


if __name__ == "__main__":
    unittest.main()
