#!/usr/bin/env bash
# Regenerates the pictures in docs/ that the README shows (needs a build).
set -euo pipefail
cd "$(dirname "$0")/.."
B=./build/apps/beeview
C=data/test_canvas/test_scene.obj
# The thesis test canvas (2 m x 2 m, z = 0): pinhole from 0.5 m, and bee views
# from 2, 1, 0.5, 0.25 and 0.1 m (thesis Illustration 5.6).
$B render --scene $C --camera pinhole --position 0,0,0.5 --direction 0,0,-1 --width 512 --height 512 \
  --hfov 126.8699 --background 0.5,0.5,0.5 -o docs/test_canvas_pinhole.png
for d in 2 1 0.5 0.25 0.1; do
  $B render --scene $C --position 0,0,$d --direction 0,0,-1 --background 0.5,0.5,0.5 -o docs/test_canvas_bee_${d}m.png
done
# The demo terrain (the default of `beeview render`): bee view and panorama from 5 m.
$B render -o docs/demo_bee_view.png
$B render --camera panoramic --width 1200 -o docs/demo_panorama.png
# The same view through a real honeybee's eyes (micro-CT, data/eyes/AM_60185-real.eye;
# credit: G. Taylor, MorphoSource 00000C646, .eye conversion by the CompoundRay authors,
# CC BY 4.0): panel layout, per-ommatidium axes, acceptance angles and focal points.
$B render --eye-file data/eyes/AM_60185-real.eye -o docs/demo_bee_view_am60185.png
# The Python walkthrough (docs/python.md): the thesis' section 6.2 snippet.
T=$(mktemp -d)
PYTHONPATH=build/python MPLBACKEND=Agg /usr/bin/python3 python/examples/thesis_snippet.py --out-dir "$T" --steps 1 > /dev/null
cp "$T"/beeview.png docs/python_bee_view.png
cp "$T"/pinhole.png docs/python_pinhole.png
rm -rf "$T"
# Five frames of the demo flight (0, 30, 50, 70 and 100 s).
T=$(mktemp -d)
$B flight --samples 132 --fps 1 --out "$T" --no-movie
oiiotool "$T"/frames/frame_000000.png "$T"/frames/frame_000030.png "$T"/frames/frame_000050.png \
  "$T"/frames/frame_000070.png "$T"/frames/frame_000100.png --mosaic 5x1 -o docs/demo_flight_frames.png
rm -rf "$T"

# --- Receptor signals (docs/receptors.md, README): the default view in RGB and
# through the honeybee's UV, blue and green receptors (false colour), side by side.
T=$(mktemp -d)
$B render -o "$T/rgb.png"
$B render --channels receptors -o "$T/receptors.png"
oiiotool "$T/rgb.png" "$T/receptors.png" --mosaic:pad=8 2x1 -o docs/images/receptors_demo.png
rm -rf "$T"

# --- Validation (docs/validation.md): `beeview eye validate` with the three
# borders and against the scanned honeybee AM_60185 (CC BY 4.0, credit above).
V=$(mktemp -d)
$B eye validate --border all --against data/eyes/AM_60185-real.eye -o "$V"
for p in outline overlap density against alignment; do cp "$V/$p.png" "docs/validation-$p.png"; done
rm -rf "$V"

# --- Accuracy vs time (docs/accuracy/): every sampling method and sample count
# against a 9900-sample Vogel reference on the demo world (a few minutes).
$B bench accuracy --out docs/accuracy
# ... and on the thesis test canvas seen from 2, 1, 0.5, 0.25 and 0.1 m.
$B bench accuracy --scene $C --position 0,0,2 --look-at 0,0,0 --distances 2,1,0.5,0.25,0.1 --out docs/accuracy/canvas
# --- Effects on demand (docs/effects/): each effect declared vs not (about 20 s).
$B bench effects --runs 7 --out docs/effects

# --- Field sites (docs/field-sites.md): a 2 km synthetic site from GeoTIFFs,
# a bee view at a place given in the site's CRS, the site from above, and the
# demo radar flight over it (the demo world's radar position in the sidecar).
S=$(mktemp -d)
$B demo-site --dem-size 2000 --out "$S"
printf '{"radar": {"lat_deg": 50.8153, "lon_deg": 8.8782, "height_m": 245.0}}\n' > "$S/dem.georef.json"
$B render --dem "$S/dem.tif" --ortho "$S/ortho.tif" --at-crs EPSG:25832,491500,5629350 --height-above-ground 3 \
  --heading 45 -o docs/field-sites/bee_view.png
$B render --dem "$S/dem.tif" --ortho "$S/ortho.tif" --camera pinhole --position 0,600,0 --direction 0,-1,0 --up 0,0,-1 \
  --width 600 --height 600 --vfov 100 -o docs/field-sites/from_above.png
T=$(mktemp -d)
$B flight --dem "$S/dem.tif" --ortho "$S/ortho.tif" --samples 132 --fps 1 --out "$T" --no-movie
oiiotool "$T"/frames/frame_000000.png "$T"/frames/frame_000030.png "$T"/frames/frame_000050.png \
  "$T"/frames/frame_000070.png "$T"/frames/frame_000100.png --mosaic 5x1 -o docs/field-sites/flight_frames.png
rm -rf "$S" "$T"
