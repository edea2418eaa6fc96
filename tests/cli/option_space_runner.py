"""The option-space test's runs (option_space.py): each command line run once
in a folder of its own, and the signature of what it wrote (files and
standard output, timings masked) to compare runs by."""
import hashlib
import itertools
import os
import re
import shutil
import subprocess
import threading
import time

# Commands whose outputs hold timings: numbers with a fraction (and
# percentages) are masked in their text, and the images of those marked True
# (plots of timings) only count by their presence. Lines that say what was
# measured (the benchmarks' "setup" line: pose, eye, effects) are kept.
TIMED = {"bench render": False, "bench accuracy": True, "bench effects": False, "bench season": False,
         "season plan": False, "season render": False}
TIMING = re.compile(r"\d+:\d\d:\d\d|[+-]?\d+\.\d+(e[+-]?\d+)?|\d+ MiB|[+-]?\d+ %")
NUMBER = re.compile(r"\d+")


def mask_timings(text):
    def mask(line):
        if re.search(r"\bsetup\b", line, re.I):
            return line
        line = TIMING.sub("#", line)
        return NUMBER.sub("#", line) if re.match(r"\s*memory\b", line) else line  # resident set sizes vary
    return "\n".join(mask(l) for l in text.split("\n"))


# Files that only record the settings of a run (a flight's sidecar): an option
# that changes nothing else has no effect, however faithfully it is recorded.
ECHO_FILES = {"flight.json"}


class Runner:
    def __init__(self, exe, root):
        self.exe, self.root = exe, root
        self.count = 0
        self.seconds = {}  # command -> (runs, seconds of wall time)
        self.cache = {}
        self.lock = threading.Lock()
        self.key_locks = {}

    def run(self, argv, key, salt=0):
        """Runs argv once (cached; `salt` > 0: another run of the same argv);
        returns (code, stderr, signature of outputs)."""
        sig_key = (tuple(argv), salt)
        with self.lock:
            key_lock = self.key_locks.setdefault(sig_key, threading.Lock())
        with key_lock:
            if sig_key not in self.cache:
                self.cache[sig_key] = self._run(argv, key, salt)
            return self.cache[sig_key]

    def _run(self, argv, key, salt):
        sig_key = (tuple(argv), salt)
        # The same folder name in every run of the same argv; outputs that
        # print it have it replaced.
        work = os.path.join(self.root, "runs", hashlib.sha1(repr(sig_key).encode()).hexdigest()[:16])
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(os.path.join(work, "sub"))
        os.makedirs(os.path.join(work, "logs2"))
        shutil.copy(os.path.join(self.root, "season.json"), work)
        env = dict(os.environ, BEEVIEW_CACHE_DIR=os.path.join(self.root, "cache"))
        t0 = time.monotonic()
        p = subprocess.run([self.exe, *argv], cwd=work, capture_output=True, text=True, env=env, timeout=300)
        returncode, stdout, stderr = p.returncode, p.stdout, p.stderr  # returncode < 0: a signal
        with self.lock:
            self.count += 1
            command = " ".join(itertools.takewhile(lambda w: not w.startswith("-"), argv[:2]))
            runs, secs = self.seconds.get(command, (0, 0.0))
            self.seconds[command] = (runs + 1, secs + time.monotonic() - t0)
        timed = key in TIMED
        files = []
        for dirpath, _, names in os.walk(work):
            for n in sorted(names):
                path = os.path.join(dirpath, n)
                rel = os.path.relpath(path, work)
                with open(path, "rb") as f:  # the folder's path and name (a Slurm job name) masked
                    data = f.read().replace(work.encode(), b"<work>").replace(os.path.basename(work).encode(), b"<w>")
                if n in ECHO_FILES:
                    data = b"settings"
                elif timed:
                    if n.endswith((".png", ".jpg")):
                        if TIMED[key]:
                            data = b"binary"
                    else:
                        data = mask_timings(data.decode("utf-8", "replace")).encode()
                files.append((rel, hashlib.sha1(data).hexdigest()))
        out = stdout.replace(work, "<work>").replace(os.path.basename(work), "<w>")
        if timed:
            out = mask_timings(out)
        signature = (tuple(sorted(files)), out)
        shutil.rmtree(work, ignore_errors=True)
        return (returncode, stderr, signature)
