#!/usr/bin/env bash
# The main job on the built-in default, from a fresh Debian 12 machine:
# installs the dependencies, builds beeview, generates the honeybee eye and
# writes its ommatidia CSV and a plot to ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/apps/beeview eye generate -o out/ommatidia.csv
./build/apps/beeview eye plot -o out/eye.png
echo "beeview: done. Open out/eye.png; the ommatidia are in out/ommatidia.csv (azimuth,elevation in degrees)."
