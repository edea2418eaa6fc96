#!/usr/bin/env bash
# Regenerates data/species/fitted/*.json (+ reports) from the micro-CT eyes in data/eyes.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${BEEVIEW_EXE:-build/apps/beeview}
credit="G. Taylor (micro-CT scans, MorphoSource 00000C646); .eye conversion by the CompoundRay authors; CC BY 4.0"
mkdir -p data/species/fitted
for f in AM_60185 AM_60186 BT_77970; do
  case $f in BT_*) animal="Bombus terrestris" ;; *) animal="Apis mellifera" ;; esac
  "$exe" eye fit-species --against "data/eyes/$f-real.eye" -o "data/species/fitted/$f.json" \
    --name "$animal specimen ${f#*_} (zone model fitted to a micro-CT eye)" --credit "$credit"
done
