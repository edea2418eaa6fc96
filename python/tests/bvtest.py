"""Helpers of the Python tests: paths, the command line, image files, the test canvas's renderer."""

import os
import subprocess
import tempfile
import unittest

import numpy as np

import beeview

SOURCE_DIR = os.environ.get("BEEVIEW_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("BEEVIEW_EXE", "")
CANVAS = os.path.join(SOURCE_DIR, "data", "test_canvas", "test_scene.obj")
DEMO_TRIANGLES = 20000  # small demo terrain, cached in $BEEVIEW_CACHE_DIR (shared by the tests)
BAD_INPUTS = os.path.join(SOURCE_DIR, "tests", "bad_inputs")


def run_cli(*args, cwd=None):
    """Runs `beeview ARGS`; returns (exit code, stdout, stderr)."""
    if not EXE:
        raise unittest.SkipTest("BEEVIEW_EXE not set (run through CTest)")
    p = subprocess.run([EXE, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def cli_ok(*args, cwd=None):
    code, out, err = run_cli(*args, cwd=cwd)
    if code != 0:
        raise AssertionError(f"beeview {' '.join(map(str, args))} exited {code}:\n{err}")
    return out


def read_ppm(path):
    """A binary PPM (P6, maxval 255) as (H, W, 3) uint8, parsed here (not by beeview)."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1  # the single whitespace after maxval
    magic, w, h, maxval = fields[0], int(fields[1]), int(fields[2]), int(fields[3])
    assert magic == b"P6" and maxval == 255, (magic, maxval)
    return np.frombuffer(data, np.uint8, count=w * h * 3, offset=pos).reshape(h, w, 3)


def canvas(**settings):
    """The 2 m test canvas seen from 3 m in front, 4 rays per ommatidium (fast)."""
    r = beeview.Renderer(CANVAS, num_samples=4, position=[0, 0, 3], **settings)
    r.look_at([0, 0, 0])
    return r


class TempDirTest(unittest.TestCase):
    @staticmethod
    def scratch():
        """A temporary folder for one `with` block."""
        return tempfile.TemporaryDirectory(prefix="beeview-pytest-")

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="beeview-pytest-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)
