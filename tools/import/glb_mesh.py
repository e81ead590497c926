"""Reads a quadface head.glb (positions, triangles, parts) with the standard library only."""
import json
import struct

PARTS = ["skin", "eye_left", "eye_right", "teeth", "teeth_lower", "tongue", "mouth_socket",
         "eyelashes", "hidden"]


def read_head_glb(path):
    data = open(path, "rb").read()
    magic, _, _ = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67, "not a glb"
    off = 12
    doc = None
    binary = None
    while off < len(data):
        length, kind = struct.unpack_from("<II", data, off)
        chunk = data[off + 8: off + 8 + length]
        if kind == 0x4E4F534A:
            doc = json.loads(chunk)
        elif kind == 0x004E4942:
            binary = chunk
        off += 8 + length
    prim = doc["meshes"][0]["primitives"][0]

    def accessor(index, fmt, width):
        acc = doc["accessors"][index]
        view = doc["bufferViews"][acc["bufferView"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        element = "<%d%s" % (width, fmt)
        # Small elements (the one-byte _PART) are padded to 4 bytes with a byteStride (glTF 3.6.2.4).
        stride = view.get("byteStride", struct.calcsize(element))
        rows = [struct.unpack_from(element, binary, start + i * stride) for i in range(acc["count"])]
        return rows if width > 1 else [r[0] for r in rows]

    pos = accessor(prim["attributes"]["POSITION"], "f", 3)
    idx = accessor(prim["indices"], "I", 1)
    parts = [PARTS[p] for p in accessor(prim["attributes"]["_PART"], "B", 1)]
    tris = [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]
    return pos, tris, parts
