#!/usr/bin/env python3
"""Writes the seed corpus of head_fuzz (corpus/head/): head.json and a small head.glb joined by
the separator that head_fuzz.cpp splits on. The heads are synthetic (a fan of triangles with one
vertex per feature point), not faces: they reach every branch of load_head, not the derivation.
Run from tests/fuzz/: python3 make_head_seeds.py"""
import json
import struct

SEPARATOR = b"\n--quadface-glb--\n"

REQUIRED = ([(2, i) for i in range(1, 15)] + [(3, i) for i in range(1, 15)] +
            [(4, i) for i in range(1, 7)] + [(5, i) for i in range(1, 5)] +
            [(8, i) for i in range(1, 11)] + [(9, i) for i in range(1, 16)] +
            [(7, 1)] + [(11, i) for i in range(1, 4)])


def glb(n, derived):
    positions = [(0.1 * (i % 9), 0.1 * (i // 9), 1.0) for i in range(n)]
    attrs = {  # name: (glTF type, component type, struct format, values per vertex, values)
        "POSITION": ("VEC3", 5126, "f", [c for p in positions for c in p]),
        "NORMAL": ("VEC3", 5126, "f", [0.0, 0.0, 1.0] * n),
        "_PART": ("SCALAR", 5121, "B", [0] * n),
    }
    if derived:
        attrs.update({
            "_REGION_IDS": ("VEC4", 5121, "B", [12, 255, 255, 255] * n),
            "_REGION_WEIGHTS": ("VEC4", 5126, "f", [1.0, 0.0, 0.0, 0.0] * n),
            "_FAP_IDS_0": ("VEC4", 5121, "B", [2, 255, 255, 255] * n),
            "_FAP_IDS_1": ("VEC4", 5121, "B", [255] * 4 * n),
            "_FAP_WEIGHTS_0": ("VEC4", 5126, "f", [0.5, 0.0, 0.0, 0.0] * n),
            "_FAP_WEIGHTS_1": ("VEC4", 5126, "f", [0.0] * 4 * n),
            "_JAW_WEIGHT": ("SCALAR", 5126, "f", [0.0] * n),
            "_HEAD_WEIGHT": ("SCALAR", 5126, "f", [1.0] * n),
        })
    indices = [v for i in range(1, n - 1) for v in (0, i, i + 1)]
    blob = b""
    views, accessors, attributes = [], [], {}

    def add(gtype, ctype, fmt, values, count):
        nonlocal blob
        while len(blob) % 4:
            blob += b"\0"
        data = struct.pack("<%d%s" % (len(values), fmt), *values)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob += data
        accessors.append({"bufferView": len(views) - 1, "componentType": ctype,
                          "count": count, "type": gtype})
        return len(accessors) - 1

    for name, (gtype, ctype, fmt, values) in attrs.items():
        attributes[name] = add(gtype, ctype, fmt, values, n)
    index_accessor = add("SCALAR", 5125, "I", indices, len(indices))
    while len(blob) % 4:
        blob += b"\0"
    doc = {"asset": {"version": "2.0"}, "buffers": [{"byteLength": len(blob)}],
           "bufferViews": views, "accessors": accessors,
           "meshes": [{"primitives": [{"attributes": attributes, "indices": index_accessor}]}],
           "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
    text = json.dumps(doc, separators=(",", ":")).encode()
    while len(text) % 4:
        text += b" "
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(blob), 0x004E4942) + blob
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body, len(indices) // 3


def head_json(n, triangles, with_fdps):
    doc = {"schema": "quadface.head", "version": 1, "name": "seed", "mesh": "head.glb",
           "vertex_count": n, "triangle_count": triangles, "parts": {"skin": [0, n]},
           "ears": False, "provenance": {"source": "tests/fuzz/make_head_seeds.py"}}
    doc["fdp"] = {"%d.%d" % g: i for i, g in enumerate(REQUIRED)} if with_fdps else {}
    if with_fdps:
        doc["derived"] = {
            "fapu": {"irisd0": 0.1, "es0": 0.6, "ens0": 0.5, "mns0": 0.3, "mw0": 0.5},
            "frame": {"origin": [0, 0, 1], "x_axis": [1, 0, 0], "y_axis": [0, 1, 0],
                      "z_axis": [0, 0, 1], "scale": 0.6},
            "rigid": {"jaw_pivot": [0, -0.5, 0], "eye_centre_left": [0.3, 0, 0.8],
                      "eye_centre_right": [-0.3, 0, 0.8], "head_pivot": [0, -1, 0]}}
    return json.dumps(doc, indent=1).encode()


for name, n, full in (("bare", 5, False), ("derived", len(REQUIRED), True)):
    data, triangles = glb(n, full)
    with open("corpus/head/%s.seed" % name, "wb") as out:
        out.write(head_json(n, triangles, full) + SEPARATOR + data)

fdp = {"schema": "quadface.fdp", "version": 1, "head": "seed", "ears": False,
       "fdp": {"%d.%d" % g: 3 * i for i, g in enumerate(REQUIRED)}, "notes": {"2.1": "chin"}}
with open("corpus/fdp_file/fdp.json", "w") as out:
    json.dump(fdp, out, indent=1)
fdp["ears"] = True
fdp["fdp"].update({"10.%d" % i: 500 + i for i in range(1, 11)})
with open("corpus/fdp_file/ears.json", "w") as out:
    json.dump(fdp, out)
