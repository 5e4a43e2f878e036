#!/usr/bin/env python3
"""Writes the glTF fixtures of tests/model/ and the fuzzer's seed corpus.

Every fixture is tiny and hand-made here, one per feature of the loader and one
per way a file can be malformed or hostile, so that a reviewer can read what a
test loads and regenerate it.  The generated files are committed; the ctest
`model_fixtures_up_to_date` runs this script with --check and fails when the
committed files differ from what it writes.

usage: python3 tests/model/make_fixtures.py [--out DIR] [--corpus DIR] [--check]

  --out DIR     where the fixtures go (default: tests/model/fixtures)
  --corpus DIR  where the fuzzer's seed corpus goes (default: tests/fuzz/corpus/gltf_loader)
  --check       write both into a temporary folder and compare them with DIR
                and the corpus folder; exit 1 listing every difference

Standard library only (json, struct, zlib, base64).  Output is deterministic:
the same script writes the same bytes.

The geometry, so that the tests can state expected numbers:

  T     the unit triangle (0,0,0) (1,0,0) (0,1,0), counter-clockwise seen from
        +z, so its face normal is +z
  QUAD  (0,0,0) (1,0,0) (1,1,0) (0,1,0), indices 0 1 2  0 2 3, normal +z
  the 4x2 RGBA texture CHECKER (rows top to bottom):
        red green blue white / black (10,20,30,255) (255,255,0,128) (0,0,0,0)
  the 2x2 RGB texture SMALL: red green / blue (40,80,120); decoded as RGBA
        with alpha 255
"""

import argparse
import base64
import filecmp
import json
import math
import os
import shutil
import struct
import sys
import tempfile
import zlib

FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = 5126, 5120, 5121, 5122, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = range(7)

GENERATOR = "attitude tests/model/make_fixtures.py"

T = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
QUAD_UV = [(0, 1), (1, 1), (1, 0), (0, 0)]
UP = (0, 0, 1)

CHECKER = [[(255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255), (255, 255, 255, 255)],
           [(0, 0, 0, 255), (10, 20, 30, 255), (255, 255, 0, 128), (0, 0, 0, 0)]]
SMALL = [[(255, 0, 0), (0, 255, 0)],
         [(0, 0, 255), (40, 80, 120)]]


# ---------------------------------------------------------------------------
# PNG
# ---------------------------------------------------------------------------

def png(rows, empty_first_idat=False):
    """An 8-bit RGB or RGBA PNG of `rows` (top to bottom), filter 0, zlib level 9;
    with `empty_first_idat`, an IDAT chunk of no bytes before the one with the data
    (valid PNG, which stb_image cannot be given: gltf_loader.cpp, png_problem)."""
    height, width, channels = len(rows), len(rows[0]), len(rows[0][0])
    raw = b"".join(b"\x00" + bytes(v for px in row for v in px) for row in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6 if channels == 4 else 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + (chunk(b"IDAT", b"") if empty_first_idat else b"") +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


# ---------------------------------------------------------------------------
# a small glTF builder
# ---------------------------------------------------------------------------

FORMAT = {FLOAT: "f", BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I"}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def pack(ctype, values):
    return struct.pack("<%d%s" % (len(values), FORMAT[ctype]), *values)


def flat(rows):
    return [v for row in rows for v in row]


class Gltf:
    """One buffer, bufferViews packed 4-byte aligned, arrays in insertion order."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": GENERATOR}}
        self.bin = bytearray()

    def add(self, key, obj):
        items = self.doc.setdefault(key, [])
        items.append(obj)
        return len(items) - 1

    def view(self, data, stride=None, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride is not None:
            v["byteStride"] = stride
        if target is not None:
            v["target"] = target
        self.bin += data
        return self.add("bufferViews", v)

    def accessor(self, view, ctype, count, kind, offset=0, normalized=False, bounds=None, sparse=None):
        a = {}
        if view is not None:
            a["bufferView"] = view
            if offset:
                a["byteOffset"] = offset
        a.update({"componentType": ctype, "count": count, "type": kind})
        if normalized:
            a["normalized"] = True
        if bounds is not None:
            a["min"], a["max"] = bounds
        if sparse is not None:
            a["sparse"] = sparse
        return self.add("accessors", a)

    def data(self, ctype, kind, rows, normalized=False, stride=None, with_bounds=False):
        """An accessor over a fresh bufferView holding `rows` (tuples of components)."""
        n = COMPONENTS[kind]
        rows = [tuple(r) if isinstance(r, (tuple, list)) else (r,) for r in rows]
        assert all(len(r) == n for r in rows)
        if stride is None:
            payload = pack(ctype, flat(rows))
        else:
            size = struct.calcsize("<%d%s" % (n, FORMAT[ctype]))
            payload = b"".join(pack(ctype, list(r)) + b"\x00" * (stride - size) for r in rows)
        view = self.view(payload, stride=stride,
                         target=ELEMENT_ARRAY_BUFFER if kind == "SCALAR" else ARRAY_BUFFER)
        bounds = None
        if with_bounds:
            bounds = ([min(r[k] for r in rows) for k in range(n)], [max(r[k] for r in rows) for k in range(n)])
        return self.accessor(view, ctype, len(rows), kind, normalized=normalized, bounds=bounds)

    def positions(self, rows):
        return self.data(FLOAT, "VEC3", rows, with_bounds=True)

    def primitive(self, positions, indices=None, index_type=USHORT, normals=None, mode=None, material=None,
                  extra=None):
        """A primitive dict; `positions`/`normals` are rows or accessor indices."""
        attrs = {"POSITION": positions if isinstance(positions, int) else self.positions(positions)}
        if normals is not None:
            attrs["NORMAL"] = normals if isinstance(normals, int) else self.data(FLOAT, "VEC3", normals)
        if extra:
            attrs.update(extra)
        p = {"attributes": attrs}
        if indices is not None:
            p["indices"] = indices if isinstance(indices, int) else self.data(index_type, "SCALAR", indices)
        if mode is not None:
            p["mode"] = mode
        if material is not None:
            p["material"] = material
        return p

    def mesh(self, *primitives, name=None):
        m = {"primitives": list(primitives)}
        if name:
            m = {"name": name, **m}
        return self.add("meshes", m)

    def node(self, **fields):
        return self.add("nodes", fields)

    def scene(self, nodes, name=None, default=True):
        s = {"nodes": nodes}
        if name:
            s = {"name": name, **s}
        i = self.add("scenes", s)
        if default and "scene" not in self.doc:
            self.doc["scene"] = i
        return i

    # -- output ---------------------------------------------------------------

    def padded_bin(self):
        out = bytes(self.bin)
        return out + b"\x00" * (-len(out) % 4)

    def finished(self, buffer):
        doc = dict(self.doc)
        if self.bin:
            doc["buffers"] = [buffer]
        return doc

    def gltf_separate(self, bin_name):
        """(JSON text, .bin bytes) with the buffer in `bin_name`."""
        data = self.padded_bin()
        return dumps(self.finished({"uri": bin_name, "byteLength": len(data)})), data

    def gltf_datauri(self):
        data = self.padded_bin()
        uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii")
        return dumps(self.finished({"uri": uri, "byteLength": len(data)}))

    def glb(self):
        data = self.padded_bin()
        doc = self.finished({"byteLength": len(data)})
        return glb_bytes(dumps(doc, compact=True).encode("utf-8"), data if self.bin else None)


def dumps(doc, compact=False):
    if compact:
        return json.dumps(doc, separators=(",", ":"))
    return json.dumps(doc, indent=1) + "\n"


def glb_bytes(json_bytes, bin_bytes=None):
    json_bytes = json_bytes + b" " * (-len(json_bytes) % 4)
    body = struct.pack("<II", len(json_bytes), 0x4E4F534A) + json_bytes
    if bin_bytes is not None:
        bin_bytes = bin_bytes + b"\x00" * (-len(bin_bytes) % 4)
        body += struct.pack("<II", len(bin_bytes), 0x004E4942) + bin_bytes
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def data_uri(mime, data):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode("ascii"))


# ---------------------------------------------------------------------------
# valid fixtures, one per feature
# ---------------------------------------------------------------------------

def textured(image):
    """QUAD with normals and TEXCOORD_0, a material with a factor and a texture."""
    g = Gltf()
    prim = g.primitive(QUAD, QUAD_INDICES, normals=[UP] * 4, material=0,
                       extra={"TEXCOORD_0": g.data(FLOAT, "VEC2", QUAD_UV)})
    g.node(name="quad", mesh=g.mesh(prim, name="quad"))
    g.scene([0])
    g.doc["materials"] = [{"name": "checker",
                           "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.5, 0.25, 1.0],
                                                    "baseColorTexture": {"index": 0}},
                           "doubleSided": True}]
    g.doc["samplers"] = [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}]  # NEAREST, CLAMP, MIRRORED
    g.doc["textures"] = [{"sampler": 0, "source": 0}]
    g.doc["images"] = [image]
    return g


def hierarchy():
    """TRS and matrix nodes three deep, and a second scene.

    nodes[0] root: translation (10,0,0), rotation 90 degrees about z, scale 2
    nodes[1] child of 0: matrix = translation (0,1,0), draws T
    nodes[2] child of 1: translation (0,0,3), draws T
    nodes[3] scene 1's only node: matrix = scale x by 3, translate (0,0,-5), draws T
    scene 0 (the default) = [0], scene 1 = [3]
    """
    g = Gltf()
    mesh = g.mesh(g.primitive(T, normals=[UP] * 3), name="triangle")
    s = math.sqrt(0.5)
    g.node(name="root", children=[1], translation=[10.0, 0.0, 0.0], rotation=[0.0, 0.0, s, s],
           scale=[2.0, 2.0, 2.0])
    g.node(name="child", children=[2], mesh=mesh,
           matrix=[1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 1.0, 0, 1.0])
    g.node(name="grandchild", mesh=mesh, translation=[0.0, 0.0, 3.0])
    g.node(name="other", mesh=mesh, matrix=[3.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, -5.0, 1.0])
    g.scene([0], name="main")
    g.scene([3], name="alt")
    return g


def indices():
    """QUAD four times: u8, u16 and u32 indices (each a different order), and
    non-indexed (six vertices, two triangles)."""
    g = Gltf()
    pos = g.positions(QUAD)
    nrm = g.data(FLOAT, "VEC3", [UP] * 4)
    prims = [g.primitive(pos, [0, 1, 2, 0, 2, 3], UBYTE, normals=nrm),
             g.primitive(pos, [1, 2, 3, 1, 3, 0], USHORT, normals=nrm),
             g.primitive(pos, [2, 3, 0, 2, 0, 1], UINT, normals=nrm),
             g.primitive([QUAD[i] for i in QUAD_INDICES], normals=[UP] * 6)]
    g.node(mesh=g.mesh(*prims))
    g.scene([0])
    return g


STRIP = [(0, 1, 0), (0, 0, 0), (1, 1, 0), (1, 0, 0), (2, 1, 0)]
FAN = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0)]
FAN_ORDER = [3, 0, 4, 1, 2]  # where FAN[i] is stored: stored[k] = FAN[FAN_ORDER[k]]


def strip_fan():
    """A non-indexed triangle strip of 5 vertices and an indexed fan of 5, both
    counter-clockwise from +z under glTF's rules (specification 3.7.2.1).

    The fan's vertices are stored shuffled (stored[k] = FAN[FAN_ORDER[k]]) and
    its indices [1, 3, 4, 0, 2] put them back in fan order."""
    g = Gltf()
    strip = g.primitive(STRIP, normals=[UP] * 5, mode=TRIANGLE_STRIP)
    stored = [FAN[i] for i in FAN_ORDER]
    fan = g.primitive(stored, [FAN_ORDER.index(i) for i in range(5)], normals=[UP] * 5, mode=TRIANGLE_FAN)
    g.node(mesh=g.mesh(strip, fan))
    g.scene([0])
    return g


def points_lines():
    """T as triangles, then points, lines, a line loop and a line strip."""
    g = Gltf()
    pos = g.positions(T)
    prims = [g.primitive(pos)] + [g.primitive(pos, mode=m) for m in (POINTS, LINES, LINE_LOOP, LINE_STRIP)]
    g.node(mesh=g.mesh(*prims))
    g.scene([0])
    return g


INTERLEAVED_NORMALS = [(0, 0, 1), (0, 0.6, 0.8), (0.6, 0, 0.8), (0, -0.6, 0.8)]
INTERLEAVED_COLORS = [(1, 0, 0, 1), (0, 1, 0, 0.5), (0, 0, 1, 0.25), (1, 1, 1, 0)]


def interleaved():
    """QUAD with POSITION, NORMAL and COLOR_0 (float RGBA) interleaved in one
    bufferView, byteStride 40 (12 + 12 + 16)."""
    g = Gltf()
    payload = b"".join(pack(FLOAT, list(p) + list(n) + list(c))
                       for p, n, c in zip(QUAD, INTERLEAVED_NORMALS, INTERLEAVED_COLORS))
    view = g.view(payload, stride=40, target=ARRAY_BUFFER)
    pos = g.accessor(view, FLOAT, 4, "VEC3", 0, bounds=([0, 0, 0], [1, 1, 0]))
    nrm = g.accessor(view, FLOAT, 4, "VEC3", 12)
    col = g.accessor(view, FLOAT, 4, "VEC4", 24)
    g.node(mesh=g.mesh(g.primitive(pos, QUAD_INDICES, normals=nrm, extra={"COLOR_0": col})))
    g.scene([0])
    return g


def sparse():
    """meshes[0]: QUAD's positions with a sparse part moving vertex 1 to (5,0,0)
    and vertex 3 to (5,5,0) (u8 sparse indices);
    meshes[1]: an accessor with no bufferView (all zeros) and a sparse part
    setting vertices 1 and 2 to (1,0,0) and (0,1,0) (u16 sparse indices): T."""
    g = Gltf()
    base = g.view(pack(FLOAT, flat(QUAD)), target=ARRAY_BUFFER)
    si = g.view(pack(UBYTE, [1, 3]))
    sv = g.view(pack(FLOAT, [5, 0, 0, 5, 5, 0]))
    pos0 = g.accessor(base, FLOAT, 4, "VEC3", bounds=([0, 0, 0], [5, 5, 0]),
                      sparse={"count": 2, "indices": {"bufferView": si, "componentType": UBYTE},
                              "values": {"bufferView": sv}})
    si1 = g.view(pack(USHORT, [1, 2]))
    sv1 = g.view(pack(FLOAT, [1, 0, 0, 0, 1, 0]))
    pos1 = g.accessor(None, FLOAT, 3, "VEC3", bounds=([0, 0, 0], [1, 1, 0]),
                      sparse={"count": 2, "indices": {"bufferView": si1, "componentType": USHORT},
                              "values": {"bufferView": sv1}})
    g.mesh(g.primitive(pos0, QUAD_INDICES, normals=[UP] * 4))
    g.mesh(g.primitive(pos1, normals=[UP] * 3))
    g.node(mesh=0)
    g.node(mesh=1, translation=[0.0, 0.0, 1.0])
    g.scene([0, 1])
    return g


def qz(deg):
    """glTF's (x, y, z, w) of a turn of `deg` degrees about z."""
    h = math.radians(deg) / 2
    return (0.0, 0.0, math.sin(h), math.cos(h))


def animated():
    """T on node 0 "wing"; three animations of its rotation (glTF 2.0, 3.11).

    animations[0] "turn": LINEAR, times 0, 1, 2.5 s, rotations about z of 0, 90,
        180 degrees (float); and a translation channel (not read)
    animations[1] "flip": STEP, times 0, 2 s, normalised shorts: about z 0 and
        -90 degrees, stored as (0, 0, 0, 32767) and (0, 0, -23170, 23170)
    animations[2] "cubic": CUBICSPLINE, times 0, 1 s, about z 0 and 90 degrees,
        in-tangents 0, out-tangent of key 0 (0, 0, 0.5, 0), of key 1 0
    """
    g = triangle(True)
    g.doc["nodes"][0]["name"] = "wing"
    t0 = g.data(FLOAT, "SCALAR", [0.0, 1.0, 2.5])
    r0 = g.data(FLOAT, "VEC4", [qz(0), qz(90), qz(180)])
    tr = g.data(FLOAT, "VEC3", [(0, 0, 0), (1, 0, 0), (2, 0, 0)])
    t1 = g.data(FLOAT, "SCALAR", [0.0, 2.0])
    r1 = g.data(SHORT, "VEC4", [(0, 0, 0, 32767), (0, 0, -23170, 23170)], normalized=True)
    t2 = g.data(FLOAT, "SCALAR", [0.0, 1.0])
    r2 = g.data(FLOAT, "VEC4", [(0, 0, 0, 0), qz(0), (0, 0, 0.5, 0), (0, 0, 0, 0), qz(90), (0, 0, 0, 0)])
    g.add("animations", {"name": "turn",
                         "samplers": [{"input": t0, "output": r0, "interpolation": "LINEAR"},
                                      {"input": t0, "output": tr}],
                         "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}},
                                      {"sampler": 1, "target": {"node": 0, "path": "translation"}}]})
    g.add("animations", {"name": "flip", "samplers": [{"input": t1, "output": r1, "interpolation": "STEP"}],
                         "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]})
    g.add("animations", {"name": "cubic", "samplers": [{"input": t2, "output": r2, "interpolation": "CUBICSPLINE"}],
                         "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]})
    return g


def animated_sparse():
    """T on node 0; one LINEAR rotation channel whose times accessor has no
    bufferView (all zeros, as glTF allows) and a sparse part setting elements 1
    and 2 to 1 and 2: times 0, 1, 2 s; rotations about z of 0, 45, 90 degrees."""
    g = triangle(True)
    si = g.view(pack(UBYTE, [1, 2]))
    sv = g.view(pack(FLOAT, [1.0, 2.0]))
    times = g.accessor(None, FLOAT, 3, "SCALAR", bounds=([0.0], [2.0]),
                       sparse={"count": 2, "indices": {"bufferView": si, "componentType": UBYTE},
                               "values": {"bufferView": sv}})
    rot = g.data(FLOAT, "VEC4", [qz(0), qz(45), qz(90)])
    g.add("animations", {"samplers": [{"input": times, "output": rot}],
                         "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]})
    return g


def animation_defects():
    """One fixture per malformed animation, each a small edit of animated()."""
    out = {}

    def anim(fn):
        return edit(animated(), fn)

    out["defects/anim_times_not_increasing.gltf"] = anim(
        lambda d, b: set_float(b, d["bufferViews"][d["accessors"][2]["bufferView"]]["byteOffset"] + 8, 1.0))
    out["defects/anim_cubic_count.gltf"] = anim(lambda d, b: d["accessors"][8].update(count=5))
    out["defects/anim_zero_rotation.gltf"] = anim(
        lambda d, b: [set_float(b, d["bufferViews"][d["accessors"][3]["bufferView"]]["byteOffset"] + 16 + 4 * k, 0.0)
                      for k in range(4)])
    out["defects/anim_integer_not_normalized.gltf"] = anim(lambda d, b: d["accessors"][6].pop("normalized"))
    out["defects/anim_bad_interpolation.gltf"] = anim(
        lambda d, b: d["animations"][1]["samplers"][0].update(interpolation="SMOOTH"))
    out["defects/anim_sampler_without_input.gltf"] = anim(lambda d, b: d["animations"][0]["samplers"][0].pop("input"))
    out["defects/anim_bad_path.gltf"] = anim(lambda d, b: d["animations"][0]["channels"][1]["target"].update(path="rotate"))
    out["defects/anim_node_missing.gltf"] = anim(lambda d, b: d["animations"][1]["channels"][0]["target"].update(node=7))
    out["defects/anim_sampler_missing.gltf"] = anim(lambda d, b: d["animations"][1]["channels"][0].update(sampler=3))
    out["defects/anim_times_not_float.gltf"] = anim(lambda d, b: d["accessors"][5].update(componentType=UINT))
    # A channel without a target node (valid with extensions; tinygltf drops it):
    # loads, with a warning naming the file's own channel index.
    out["defects/anim_channel_without_node.gltf"] = anim(
        lambda d, b: d["animations"][0]["channels"][0]["target"].pop("node"))
    return out


def quantized():
    """KHR_mesh_quantization, required.

    meshes[0]: POSITION as plain SHORT (0,0,0) (100,0,0) (0,100,0) under a node
      scaled by 0.01, so T; NORMAL as normalised BYTE (0,0,127) = +z;
      TEXCOORD_0 as normalised USHORT (0,0) (65535,0) (0,65535) = (0,0) (1,0) (0,1);
      COLOR_0 as normalised UBYTE RGBA (255,0,0,255) (0,255,0,255) (0,0,255,51)
    meshes[1]: POSITION as normalised BYTE (-128,0,0) (127,0,0) (0,127,0) =
      (-1,0,0) (1,0,0) (0,1,0) (-128 clamps to -1); NORMAL as normalised SHORT
      (0,0,32767) = +z; TEXCOORD_0 as plain UBYTE (0,0) (1,0) (0,1)
    VEC3 SHORT and BYTE data are padded to 4-byte strides (8 and 4), as the
    extension requires."""
    g = Gltf()
    g.doc["extensionsUsed"] = ["KHR_mesh_quantization"]
    g.doc["extensionsRequired"] = ["KHR_mesh_quantization"]
    pos0 = g.data(SHORT, "VEC3", [(0, 0, 0), (100, 0, 0), (0, 100, 0)], stride=8, with_bounds=True)
    nrm0 = g.data(BYTE, "VEC3", [(0, 0, 127)] * 3, normalized=True, stride=4)
    uv0 = g.data(USHORT, "VEC2", [(0, 0), (65535, 0), (0, 65535)], normalized=True)
    col0 = g.data(UBYTE, "VEC4", [(255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 51)], normalized=True)
    pos1 = g.data(BYTE, "VEC3", [(-128, 0, 0), (127, 0, 0), (0, 127, 0)], normalized=True, stride=4,
                  with_bounds=True)
    nrm1 = g.data(SHORT, "VEC3", [(0, 0, 32767)] * 3, normalized=True, stride=8)
    uv1 = g.data(UBYTE, "VEC2", [(0, 0), (1, 0), (0, 1)], stride=4)
    g.mesh(g.primitive(pos0, normals=nrm0, material=0, extra={"TEXCOORD_0": uv0, "COLOR_0": col0}))
    g.mesh(g.primitive(pos1, normals=nrm1, material=0, extra={"TEXCOORD_0": uv1}))
    g.node(mesh=0, scale=[0.01, 0.01, 0.01])
    g.node(mesh=1, translation=[0.0, 0.0, 1.0])
    g.scene([0, 1])
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["images"] = [{"uri": data_uri("image/png", png(SMALL))}]
    return g


NORMALS_FLAT = [(0, 0, 0), (5, 0, 0), (0, 5, 0),     # counter-clockwise from +z: normal +z
                (0, 0, 0), (0, 0, 5), (5, 0, 0),     # counter-clockwise from +y: normal +y
                (0, 0, 0), (0, 5, 0), (0, 0, 5)]     # counter-clockwise from +x: normal +x


def normals():
    """meshes[0]: three triangles of side 5 and no NORMAL (flat normals +z, +y, +x);
    meshes[1]: T indexed, with NORMAL of length 2 along +z (returned unit)."""
    g = Gltf()
    g.mesh(g.primitive(NORMALS_FLAT))
    g.mesh(g.primitive(T, [0, 1, 2], normals=[(0, 0, 2)] * 3))
    g.node(mesh=0)
    g.node(mesh=1)
    g.scene([0, 1])
    return g


def colors():
    """T five times with COLOR_0: float RGB, float RGBA, normalised UBYTE RGB,
    normalised UBYTE RGBA, normalised USHORT RGBA."""
    g = Gltf()
    pos = g.positions(T)
    nrm = g.data(FLOAT, "VEC3", [UP] * 3)
    cols = [g.data(FLOAT, "VEC3", [(1, 0, 0), (0, 1, 0), (0, 0, 1)]),
            g.data(FLOAT, "VEC4", [(1, 0, 0, 0.5), (0, 1, 0, 0.25), (0, 0, 1, 1)]),
            g.data(UBYTE, "VEC3", [(255, 0, 0), (0, 255, 0), (0, 0, 255)], normalized=True, stride=4),
            g.data(UBYTE, "VEC4", [(255, 0, 0, 255), (0, 255, 0, 0), (0, 0, 255, 51)], normalized=True),
            g.data(USHORT, "VEC4", [(65535, 0, 0, 65535), (0, 65535, 0, 0), (0, 0, 65535, 65535)],
                   normalized=True)]
    g.node(mesh=g.mesh(*[g.primitive(pos, normals=nrm, extra={"COLOR_0": c}) for c in cols]))
    g.scene([0])
    return g


def mirrored():
    """nodes[0]: scale (-1,1,1), T without normals (flat normals);
    nodes[1]: scale (-1,1,1), T with NORMAL +z;
    nodes[2]: scale (-1,-1,1) (a rotation by 180 degrees, no mirror), T with NORMAL +z.
    Mirroring in x keeps the triangle facing +z: its winding must be flipped
    so that it stays counter-clockwise from +z, and its normal stays +z."""
    g = Gltf()
    g.mesh(g.primitive(T))
    g.mesh(g.primitive(T, [0, 1, 2], normals=[UP] * 3))
    g.node(mesh=0, scale=[-1.0, 1.0, 1.0])
    g.node(mesh=1, scale=[-1.0, 1.0, 1.0], translation=[0.0, 0.0, 1.0])
    g.node(mesh=1, scale=[-1.0, -1.0, 1.0], translation=[0.0, 0.0, 2.0])
    g.scene([0, 1, 2])
    return g


def bounds():
    """Two triangles spanning the box (2,3,4)-(6,5,5): centre (4,4,4.5), largest
    side 4 along x, so --fit scales by 0.5 into (-1,-0.5,-0.25)-(1,0.5,0.25)."""
    g = Gltf()
    g.mesh(g.primitive([(2, 3, 4), (6, 3, 4), (6, 5, 5), (2, 3, 4), (6, 5, 5), (2, 5, 5)]))
    g.node(mesh=0)
    g.scene([0])
    return g


def dot_slash():
    """QUAD with its buffer named "./textured.bin": a relative uri that stays in
    the folder and must load like "textured.bin"."""
    g = textured({"uri": "checker.png"})
    text, _ = g.gltf_separate("./textured.bin")
    return text


# ---------------------------------------------------------------------------
# malformed and hostile fixtures, one per failure mode (fixtures/bad/)
# ---------------------------------------------------------------------------

def triangle(with_normals=False):
    """T in one mesh, one node, one scene."""
    g = Gltf()
    g.node(mesh=g.mesh(g.primitive(T, normals=[UP] * 3 if with_normals else None)))
    g.scene([0])
    return g


def separate_with_buffer_uri(uri):
    g = triangle()
    doc = g.finished({"uri": uri, "byteLength": len(g.padded_bin())})
    return dumps(doc)


def with_image_uri(uri):
    """T with a material whose texture's image is `uri`; the buffer is a data URI."""
    g = triangle()
    g.doc["meshes"][0]["primitives"][0]["material"] = 0
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["images"] = [{"uri": uri}]
    return g.gltf_datauri()


def edit(g, fn):
    """The data URI .gltf of `g` after fn(doc, bin) edited its JSON or bytes."""
    fn(g.doc, g.bin)
    return g.gltf_datauri()


def set_float(binary, offset, value):
    binary[offset:offset + 4] = struct.pack("<f", value)


def bad_fixtures(glb_ok):
    """{relative path: bytes or str}."""
    out = {}
    # [1] files
    out["bad/traversal_buffer.gltf"] = separate_with_buffer_uri("../textured.bin")
    out["bad/traversal_buffer_encoded.gltf"] = separate_with_buffer_uri("%2e%2e/textured.bin")
    out["bad/traversal_image.gltf"] = with_image_uri("../checker.png")
    out["bad/traversal_image_encoded.gltf"] = with_image_uri("%2e%2e/checker.png")
    out["bad/absolute.gltf"] = separate_with_buffer_uri("/etc/passwd")
    out["bad/directory.gltf"] = separate_with_buffer_uri("subdir")
    out["bad/subdir/README"] = "A folder, so that bad/directory.gltf can name one.\n"
    out["bad/missing_file.gltf"] = separate_with_buffer_uri("missing.bin")

    # [2] the GLB container (glb_ok is textured.glb: JSON chunk, then BIN chunk)
    json_len = struct.unpack_from("<I", glb_ok, 12)[0]
    bin_at = 20 + json_len
    out["bad/truncated.glb"] = glb_ok[:len(glb_ok) - 100]
    out["bad/truncated_header.glb"] = glb_ok[:12]
    b = bytearray(glb_ok)
    struct.pack_into("<I", b, 12, len(glb_ok))  # the JSON chunk claims the whole file and more
    out["bad/json_chunk_too_long.glb"] = bytes(b)
    b = bytearray(glb_ok)
    struct.pack_into("<I", b, bin_at, len(glb_ok))  # the BIN chunk claims more than is left
    out["bad/bin_chunk_too_long.glb"] = bytes(b)
    b = bytearray(glb_ok)
    struct.pack_into("<I", b, 4, 1)
    out["bad/version.glb"] = bytes(b)

    # [3] JSON and buffers
    g = triangle()
    doc = g.finished({"uri": "data:application/octet-stream;base64,AAAA!AAA", "byteLength": 6})
    out["bad/base64.gltf"] = dumps(doc)
    g = triangle()
    data = g.padded_bin()
    doc = g.finished({"uri": data_uri("application/octet-stream", data), "byteLength": len(data) + 4})
    out["bad/datauri_length.gltf"] = dumps(doc)
    out["bad/view_past_buffer.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(byteLength=48))
    out["bad/missing_buffer.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(buffer=3))
    out["bad/stride_not_multiple.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(byteStride=6))
    out["bad/stride_too_large.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(byteStride=256))
    # 36 bytes hold three VEC3 floats tightly; a stride of 16 needs 16 * 2 + 12 = 44
    out["bad/stride_overrun.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(byteStride=16))
    # a stride of 8 is shorter than one VEC3 float element (12 bytes)
    out["bad/stride_too_small.gltf"] = edit(triangle(), lambda d, b: d["bufferViews"][0].update(byteStride=8))
    # POSITION reads 4 vertices (48 bytes) from a 36-byte bufferView
    out["bad/accessor_past_view.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].update(count=4))
    out["bad/huge_count.gltf"] = edit(triangle(True), lambda d, b: d["accessors"][0].update(count=2147483647))
    out["bad/count_out_of_range.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].update(count=4294967299))
    out["bad/nan_position.gltf"] = edit(triangle(), lambda d, b: set_float(b, 16, float("nan")))  # vertex 1, y
    out["bad/infinite_normal.gltf"] = edit(triangle(True), lambda d, b: set_float(b, 36 + 8, float("inf")))

    g = triangle()
    g.doc["meshes"][0]["primitives"][0]["indices"] = g.data(UBYTE, "SCALAR", [0, 1, 7])
    out["bad/index_out_of_range.gltf"] = g.gltf_datauri()

    # structure
    g = triangle()
    g.doc["nodes"] = [{"children": [1]}, {"children": [2], "mesh": 0}, {"children": [0]}]
    out["bad/node_cycle.gltf"] = g.gltf_datauri()
    g = triangle()
    g.doc["nodes"] = [{"children": [2]}, {"children": [2]}, {"mesh": 0}]
    g.doc["scenes"] = [{"nodes": [0, 1]}]
    out["bad/two_parents.gltf"] = g.gltf_datauri()
    g = triangle()
    g.doc["nodes"][0]["children"] = [0]
    out["bad/own_child.gltf"] = g.gltf_datauri()
    g = triangle()
    deep = 0
    for _ in range(100):
        deep = [deep]
    g.doc["extras"] = deep
    out["bad/deep_json.gltf"] = g.gltf_datauri()
    g = triangle()
    g.doc["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    g.doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    out["bad/required_extension.gltf"] = g.gltf_datauri()
    g = triangle()
    g.doc["nodes"] = [{"children": [i + 1]} for i in range(299)] + [{"mesh": 0}]
    out["bad/node_depth.gltf"] = g.gltf_datauri()  # 300 deep, the limit is 256
    out["bad/invalid_json.gltf"] = '{"asset": {"version": "2.0"}, "nodes": [\n'
    out["bad/empty.gltf"] = b""
    # not a file fault but a limit: 3 vertices drawn, run with vertices=2
    out["bad/limit_vertices.gltf"] = triangle(True).gltf_datauri()
    return out


# ---------------------------------------------------------------------------
# reproductions of loader defects found by these tests (fixtures/defects/)
# ---------------------------------------------------------------------------

def long_json_paths(key_length=1000, depth=40, elements=4000):
    """Valid glTF (no meshes) whose "extras" nest `depth` objects with keys of
    `key_length` characters around an array of `elements` zeros: about 48 KB."""
    inner = [0] * elements
    for d in range(depth):
        inner = {chr(ord("a") + d % 26) * key_length: inner}
    return json.dumps({"asset": {"version": "2.0", "generator": GENERATOR}, "extras": inner},
                      separators=(",", ":")) + "\n"


def defect_fixtures():
    out = {}
    # An accessor's bufferView of -5 is neither absent nor an index.
    out["defects/negative_buffer_view.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].update(bufferView=-5))
    # Messages that tinygltf writes, not naming the element.
    out["defects/count_not_integer.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].update(count=3.5))
    out["defects/accessor_without_type.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].pop("type"))
    g = triangle()
    g.doc["meshes"][0]["primitives"][0]["material"] = 0
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["images"] = [{"bufferView": g.view(png(SMALL)), "mimeType": "image/png",
                        "uri": data_uri("image/png", png(SMALL))}]
    out["defects/image_uri_and_buffer_view.gltf"] = g.gltf_datauri()
    out["defects/accessor_mat4.gltf"] = edit(triangle(), lambda d, b: d["accessors"][0].update(type="MAT4"))
    # GLB layouts that tinygltf rejects in its own words.
    g = triangle(True)
    data = g.padded_bin()
    js = dumps(g.finished({"byteLength": len(data)}), compact=True).encode("utf-8")
    assert len(js) % 4 != 0
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
    out["defects/json_chunk_unpadded.glb"] = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
    padded = js + b" " * (-len(js) % 4)
    odd = data + b"\x00\x00"  # 74 bytes: not a multiple of 4
    body = struct.pack("<II", len(padded), 0x4E4F534A) + padded + struct.pack("<II", len(odd), 0x004E4942) + odd
    out["defects/bin_chunk_unaligned.glb"] = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
    empty = json.dumps({"asset": {"version": "2.0"}, "nodes": [{}], "scenes": [{"nodes": [0]}]}).encode("utf-8")
    empty += b" " * (-len(empty) % 4)
    body = struct.pack("<II", len(empty), 0x4E4F534A) + empty + struct.pack("<II", 0, 0x004E4942)
    out["defects/empty_bin_chunk.glb"] = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
    # Memory: a small file that makes the loader allocate a lot.
    out["defects/json_long_paths.gltf"] = long_json_paths()
    g = triangle(True)
    g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = g.data(FLOAT, "VEC4", [(1, 1, 1, 1)] * 3)
    out["defects/color_count_huge.gltf"] = edit(g, lambda d, b: d["accessors"][2].update(count=16000000))
    # Images that no material uses, each 1024 x 1024 (4 MiB as RGBA, a 4 KB PNG).
    g = triangle()
    side = 1024
    blank = png([[(0, 0, 0, 0)] * side] * side)
    g.doc["images"] = [{"uri": data_uri("image/png", blank)} for _ in range(4)]
    out["defects/unused_images.gltf"] = g.gltf_datauri()
    # A texture whose PNG starts its image data with an empty IDAT chunk: the
    # null memcpy in stb_image that the fuzzer found (tests/fuzz/found/gltf_loader/).
    g = triangle()
    g.doc["meshes"][0]["primitives"][0]["material"] = 0
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["images"] = [{"uri": data_uri("image/png", png(SMALL, empty_first_idat=True))}]
    out["defects/png_empty_first_idat.gltf"] = g.gltf_datauri()
    return out


# Two OBJ files for the assimp round trip (tests/model/test_assimp_interop.py).
CUBE_OBJ = """# A unit cube of six quads, no normals (attitude computes flat ones).
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""

PLANE_OBJ = """# Two quads and a triangle in the plane z = 0, with a normal per corner.
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 2 1 0
v 3 0.5 0
vn 0 0 1
f 1//1 2//1 3//1 4//1
f 2//1 5//1 6//1 3//1
f 5//1 7//1 6//1
"""


# ---------------------------------------------------------------------------

def all_fixtures():
    """{relative path: bytes or str} for fixtures/ and for the corpus."""
    fx = {}
    checker = png(CHECKER)
    g = textured({"uri": "checker.png", "name": "checker"})
    fx["textured.gltf"], fx["textured.bin"] = g.gltf_separate("textured.bin")
    fx["checker.png"] = checker
    fx["datauri.gltf"] = textured({"uri": data_uri("image/png", checker), "name": "checker"}).gltf_datauri()
    g = textured(None)
    g.doc["images"] = [{"name": "small", "mimeType": "image/png", "bufferView": g.view(png(SMALL))}]
    fx["textured.glb"] = g.glb()
    fx["hierarchy.gltf"] = hierarchy().gltf_datauri()
    fx["indices.gltf"] = indices().gltf_datauri()
    fx["strip_fan.gltf"] = strip_fan().gltf_datauri()
    fx["points_lines.gltf"] = points_lines().gltf_datauri()
    fx["interleaved.gltf"] = interleaved().gltf_datauri()
    fx["sparse.gltf"] = sparse().gltf_datauri()
    fx["quantized.gltf"] = quantized().gltf_datauri()
    fx["normals.gltf"] = normals().gltf_datauri()
    fx["colors.gltf"] = colors().gltf_datauri()
    fx["mirrored.gltf"] = mirrored().gltf_datauri()
    fx["bounds.gltf"] = bounds().gltf_datauri()
    fx["mirrored.glb"] = mirrored().glb()
    fx["dot_slash.gltf"] = dot_slash()
    fx["animated.gltf"] = animated().gltf_datauri()
    fx["animated.glb"] = animated().glb()
    fx["animated_sparse.gltf"] = animated_sparse().gltf_datauri()
    fx.update(animation_defects())
    fx.update(bad_fixtures(fx["textured.glb"]))
    fx.update(defect_fixtures())
    fx["cube.obj"] = CUBE_OBJ
    fx["plane.obj"] = PLANE_OBJ

    # The fuzzer's seeds: self-contained (data URIs or GLB), valid, small.
    corpus = {}
    for name in ["datauri.gltf", "textured.glb", "hierarchy.gltf", "indices.gltf", "strip_fan.gltf",
                 "interleaved.gltf", "sparse.gltf", "quantized.gltf", "colors.gltf", "mirrored.glb",
                 "points_lines.gltf", "animated.glb", "animated_sparse.gltf"]:
        corpus[name] = fx[name]
    return fx, corpus


def write_tree(root, files):
    for rel, content in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(content.encode("utf-8") if isinstance(content, str) else content)


def compare_tree(expected_root, actual_root, files):
    problems = []
    for rel in sorted(files):
        a, b = os.path.join(expected_root, rel), os.path.join(actual_root, rel)
        if not os.path.isfile(b):
            problems.append("missing: %s" % b)
        elif not filecmp.cmp(a, b, shallow=False):
            problems.append("differs: %s" % b)
    for dirpath, _, names in os.walk(actual_root):
        for n in names:
            rel = os.path.relpath(os.path.join(dirpath, n), actual_root)
            if rel not in files:
                problems.append("not written by make_fixtures.py: %s" % os.path.join(actual_root, rel))
    return problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "fixtures"))
    ap.add_argument("--corpus", default=os.path.join(here, "..", "fuzz", "corpus", "gltf_loader"))
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    fx, corpus = all_fixtures()
    if not args.check:
        write_tree(args.out, fx)
        write_tree(args.corpus, corpus)
        print("wrote %d fixtures to %s and %d seeds to %s" % (len(fx), args.out, len(corpus), args.corpus))
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        write_tree(os.path.join(tmp, "fx"), fx)
        write_tree(os.path.join(tmp, "corpus"), corpus)
        problems = (compare_tree(os.path.join(tmp, "fx"), args.out, fx) +
                    compare_tree(os.path.join(tmp, "corpus"), args.corpus, corpus))
    for p in problems:
        print(p)
    if problems:
        print("the committed fixtures are not what make_fixtures.py writes; run it and review the diff")
        return 1
    print("%d fixtures and %d seeds are up to date" % (len(fx), len(corpus)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
