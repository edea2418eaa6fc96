#!/usr/bin/env bash
# The main job on the built-in default, from a fresh Debian 12 machine:
# installs the dependencies, builds beeview, and runs `beeview render` with no
# arguments: the bee view of the demo terrain (generated once, ~1 M triangles,
# cached) from 5 m above the ground. Also writes the honeybee eye (CSV + plot).
# Everything lands in ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
rm -f out/bee-view.png
(cd out && ../build/apps/beeview render)
./build/apps/beeview eye generate -o out/ommatidia.csv
./build/apps/beeview eye plot -o out/eye.png
echo "beeview: done. Open out/bee-view.png (what a bee sees) and out/eye.png (its eye);"
echo "         the ommatidia are in out/ommatidia.csv (azimuth,elevation in degrees)."
