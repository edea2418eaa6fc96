#!/usr/bin/env python3
"""Writes the small glTF scene of docs/gltf.md into a folder: a green ground,
a red, a blue and a yellow box (vertex colours), CompoundRay's simple_sky,
and three cameras: a perspective "overview", a compound eye "bee" with
data/eyes/1000-equidistant.eye (its node scaled 0.01: the eye's 0.1 units
become 1 mm) and a "panoramic" one.
    python3 scripts/make-gltf-demo.py OUT_DIR
"""
import base64, json, os, shutil, struct, sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "eyes", "1000-equidistant.eye")
shutil.copy(src, os.path.join(out, "1000-equidistant.eye"))

bin_ = bytearray()
views, accessors = [], []
def view(data):
    while len(bin_) % 4: bin_.append(0)
    views.append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(data)})
    bin_.extend(data)
    return len(views) - 1
def acc(fmt, values, comp, type_, count):
    accessors.append({"bufferView": view(struct.pack("<%d%s" % (len(values), fmt), *values)),
                      "componentType": comp, "count": count, "type": type_})
    return len(accessors) - 1

def box(cx, cz, size, height, rgb):
    p, c, idx = [], [], []
    s = size / 2
    corners = [(x, y, z) for x in (cx - s, cx + s) for y in (0, height) for z in (cz - s, cz + s)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    for k, f in enumerate(faces):
        shade = 0.6 + 0.4 * (k % 3) / 2
        base = len(p) // 3
        for v in f:
            p.extend(corners[v]); c.extend([ch * shade for ch in rgb])
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3])
    return p, c, idx

meshes = []
ground = [-30, 0, -30, 30, 0, -30, 30, 0, 30, -30, 0, 30]
g = acc("f", ground, 5126, "VEC3", 4)
gi = acc("I", [0, 2, 1, 0, 3, 2], 5125, "SCALAR", 6)
meshes.append({"name": "ground", "primitives": [{"attributes": {"POSITION": g}, "indices": gi, "material": 0}]})
for (cx, cz, size, h, rgb) in [(-1.5, -4, 1.2, 1.5, (0.85, 0.15, 0.1)), (1.5, -5, 1.0, 2.5, (0.1, 0.25, 0.85)),
                               (0.3, -8, 2.0, 1.0, (0.9, 0.8, 0.1))]:
    p, c, idx = box(cx, cz, size, h, rgb)
    meshes.append({"primitives": [{"attributes": {"POSITION": acc("f", p, 5126, "VEC3", len(p) // 3),
                                                  "COLOR_0": acc("f", c, 5126, "VEC3", len(c) // 3)},
                                   "indices": acc("I", idx, 5125, "SCALAR", len(idx))}]})
nodes = [{"mesh": i} for i in range(len(meshes))]
cams = [{"name": "overview", "type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.6, "znear": 0.01}},
        {"name": "bee", "type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.001},
         "extras": {"compound-eye": "true", "compound-structure": "1000-equidistant.eye",
                    "compound-projection": "spherical_orientationwise"}},
        {"name": "panoramic", "type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.001},
         "extras": {"panoramic": "true"}}]
nodes.append({"camera": 0, "translation": [4, 3, 2], "rotation": [-0.14, 0.33, 0.05, 0.93]})
nodes.append({"camera": 1, "translation": [0, 0.6, 0], "scale": [0.01, 0.01, 0.01]})
nodes.append({"camera": 2, "translation": [0, 0.6, 0]})
doc = {"asset": {"version": "2.0", "generator": "beeview scripts/make-gltf-demo.py"}, "scene": 0,
       "scenes": [{"nodes": list(range(len(nodes))), "extras": {"background-shader": "simple_sky"}}],
       "nodes": nodes, "meshes": meshes, "cameras": cams,
       "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.55, 0.2, 1]}}],
       "accessors": accessors, "bufferViews": views,
       "buffers": [{"byteLength": len(bin_),
                    "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(bin_)).decode()}]}
with open(os.path.join(out, "demo.gltf"), "w") as f:
    json.dump(doc, f, indent=1)
