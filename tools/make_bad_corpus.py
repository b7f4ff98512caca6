#!/usr/bin/python3
"""Writes the malformed-input corpus in tests/data/bad/.

Each bad file is derived from one valid file with exactly one defect, and
tests/data/bad/expected.json maps it to the substring its error message must contain. The
valid files themselves (a tetrahedron as .gltf with a sidecar .bin, as .gltf with a data URI,
and as .glb; and a scene) are written to tests/data/bad/valid/; they are built here from first
principles (struct.pack), not by subdivkit, so that the corpus does not depend on the writer
it is used to test.

    /usr/bin/python3 tools/make_bad_corpus.py            # (re)writes tests/data/bad/
    /usr/bin/python3 tools/make_bad_corpus.py --check    # fails if the folder is out of date

Files found by fuzzing go to tests/data/bad/fuzz/ by hand (see tools/fuzz.sh), with their
expected error in expected.json's "fuzz" section; this script keeps that section as it is.
"""

import base64
import copy
import json
import math
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "bad")

# ---- the valid tetrahedron ------------------------------------------------------------------

S2, S6 = math.sqrt(2.0), math.sqrt(6.0)
POSITIONS = [(0.0, 0.0, -1.0), (0.0, 2 * S2 / 3, 1 / 3), (-S6 / 3, -S2 / 3, 1 / 3),
             (S6 / 3, -S2 / 3, 1 / 3)]
TRIANGLES = [(0, 2, 1), (3, 1, 2), (0, 1, 3), (0, 3, 2)]


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def binary(positions=POSITIONS, triangles=TRIANGLES, normals=None):
    """POSITION (float32 vec3), NORMAL (the unit positions unless given), uint16 indices,
    4-byte aligned."""
    pos = b"".join(struct.pack("<3f", *p) for p in positions)
    nor = b"".join(struct.pack("<3f", *p) for p in (normals or positions))
    idx = b"".join(struct.pack("<3H", *t) for t in triangles)
    idx += b"\0" * ((4 - len(idx) % 4) % 4)
    return pos + nor + idx, len(pos), len(nor), 2 * 3 * len(triangles)


def document(bin_len, pos_len, nor_len, idx_len, uri):
    lo = [min(f32(p[k]) for p in POSITIONS) for k in range(3)]
    hi = [max(f32(p[k]) for p in POSITIONS) for k in range(3)]
    buffer = {"byteLength": bin_len}
    if uri is not None:
        buffer["uri"] = uri
    return {
        "asset": {"version": "2.0", "generator": "tools/make_bad_corpus.py"},
        "buffers": [buffer],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": pos_len, "target": 34962},
            {"buffer": 0, "byteOffset": pos_len, "byteLength": nor_len, "target": 34962},
            {"buffer": 0, "byteOffset": pos_len + nor_len, "byteLength": idx_len, "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "mode": 4}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }


def glb(doc, bin_bytes, json_pad=True):
    text = json.dumps(doc, separators=(",", ":")).encode()
    if json_pad:
        text += b" " * ((4 - len(text) % 4) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if bin_bytes is not None:
        chunks += struct.pack("<II", len(bin_bytes), 0x004E4942) + bin_bytes
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


BIN, POS_LEN, NOR_LEN, IDX_LEN = binary()
EXTERNAL = document(len(BIN), POS_LEN, NOR_LEN, IDX_LEN, "tetra.bin")
EMBEDDED = document(len(BIN), POS_LEN, NOR_LEN, IDX_LEN,
                    "data:application/octet-stream;base64," + base64.b64encode(BIN).decode())
BINARY = document(len(BIN), POS_LEN, NOR_LEN, IDX_LEN, None)

SCENE = {
    "image": {"width": 64, "height": 48, "background": [0, 0, 0]},
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 45},
    "shading": "phong",
    "material": {"ka": [0.1, 0.1, 0.1], "kd": [0.8, 0.8, 0.8], "ks": [0.5, 0.5, 0.5], "shininess": 32},
    "lights": [{"position": [1, 2, 3, 1], "spot_direction": [0, 0, -1], "spot_cutoff": 180}],
}

# ---- the defects ------------------------------------------------------------------------------

files = {}     # relative path -> bytes
expected = {}  # relative path -> error substring


def add(name, data, error):
    files[name] = data if isinstance(data, bytes) else data.encode()
    expected[name] = error


def gltf_with(change, error, name, base=EXTERNAL):
    doc = copy.deepcopy(base)
    change(doc)
    add(name, json.dumps(doc, indent=1), error)


def setp(path, value):
    """A change that sets doc[path...] = value (a path of keys and indices)."""
    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return change


def delp(path):
    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return change


def glb_bytes(version=2, length_delta=0, chunks=None):
    """A GLB with explicit chunks [(type, payload, stated_length or None)]."""
    body = b""
    for ctype, payload, stated in chunks:
        body += struct.pack("<II", len(payload) if stated is None else stated, ctype) + payload
    return b"glTF" + struct.pack("<II", version, 12 + len(body) + length_delta) + body


def padded_json(doc):
    text = json.dumps(doc, separators=(",", ":")).encode()
    return text + b" " * ((4 - len(text) % 4) % 4)


JSON, BINC = 0x4E4F534A, 0x004E4942
GOOD_GLB = glb(BINARY, BIN)
J = padded_json(BINARY)

# GLB container
add("glb/bad_magic.glb", b"glTX" + GOOD_GLB[4:], "invalid JSON")
add("glb/version_1.glb", glb_bytes(version=1, chunks=[(JSON, J, None), (BINC, BIN, None)]), "GLB version 1")
add("glb/length_too_small.glb", glb_bytes(length_delta=-8, chunks=[(JSON, J, None), (BINC, BIN, None)]),
    "(trailing bytes)")
add("glb/length_too_large.glb", glb_bytes(length_delta=64, chunks=[(JSON, J, None), (BINC, BIN, None)]),
    "(truncated)")
add("glb/truncated_half.glb", GOOD_GLB[: len(GOOD_GLB) // 2], "(truncated)")
add("glb/truncated_header.glb", GOOD_GLB[:10], "the GLB header is truncated")
add("glb/json_chunk_length_overflow.glb",
    glb_bytes(chunks=[(JSON, J, 0xFFFFFFF0), (BINC, BIN, None)]), "GLB chunk 0 says 4294967280 bytes")
add("glb/first_chunk_not_json.glb", glb_bytes(chunks=[(BINC, BIN, None), (JSON, J, None)]),
    "the first GLB chunk is not JSON")
RAW = json.dumps(BINARY, separators=(",", ":")).encode()
add("glb/json_chunk_unaligned.glb",
    glb_bytes(chunks=[(JSON, RAW + b" " * (1 + (4 - (len(RAW) + 1) % 4) % 4 + 1), None), (BINC, BIN, None)]),
    "is not a multiple of 4")
add("glb/bin_chunk_missing.glb", glb_bytes(chunks=[(JSON, J, None)]), "BIN chunk, which is missing")
add("glb/bin_chunk_short.glb", glb_bytes(chunks=[(JSON, J, None), (BINC, BIN[:-8], None)]),
    "the BIN chunk has")
add("glb/bin_chunk_length_past_end.glb", glb_bytes(chunks=[(JSON, J, None), (BINC, BIN, len(BIN) + 4096)]),
    "GLB chunk 1 says")
add("glb/second_json_chunk.glb", glb_bytes(chunks=[(JSON, J, None), (JSON, J, None)]),
    "is a second JSON chunk")
whole = glb_bytes(chunks=[(JSON, J, None), (BINC, BIN, None)])
add("glb/trailing_partial_chunk.glb", whole[:8] + struct.pack("<I", len(whole) + 4) + whole[12:] + b"\0\0\0\0",
    "is truncated (4 of 8 header bytes)")
add("glb/invalid_json_chunk.glb", glb_bytes(chunks=[(JSON, J[:-12] + b"    ", None), (BINC, BIN, None)]),
    "invalid JSON")
add("glb/empty_json_chunk.glb", glb_bytes(chunks=[(JSON, b"", None), (BINC, BIN, None)]), "invalid JSON")
add("glb/uri_in_glb_escapes.glb",
    glb_bytes(chunks=[(JSON, padded_json({**BINARY, "buffers": [{"byteLength": len(BIN), "uri": "../../etc/passwd"}]}), None),
                      (BINC, BIN, None)]),
    "escapes the file's folder")

# JSON document
text = json.dumps(EXTERNAL, indent=1)
add("json/truncated.gltf", text[: len(text) // 2], "invalid JSON")
add("json/empty.gltf", "", "invalid JSON")
add("json/not_json.gltf", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "invalid JSON")
add("json/not_an_object.gltf", "[1, 2, 3]", "the JSON is not an object")
add("json/deep_nesting.gltf", text.rstrip()[:-1] + ', "extras": ' + "[" * 100000 + "]" * 100000 + "}",
    "the JSON nests deeper than 64 levels")
gltf_with(delp(["asset"]), "missing asset", "json/missing_asset.gltf")
gltf_with(setp(["asset"], "2.0"), "asset is not an object", "json/asset_not_object.gltf")
gltf_with(setp(["asset", "version"], "1.0"), "asset.version \"1.0\" is not 2.x", "json/asset_version_1.gltf")
gltf_with(delp(["asset", "version"]), "asset.version is missing", "json/asset_version_missing.gltf")
gltf_with(setp(["buffers"], {"byteLength": 4}), "buffers is not an array", "json/buffers_not_array.gltf")
gltf_with(setp(["accessors", 0], 7), "accessors[0] is not an object", "json/accessor_not_object.gltf")

# buffers, views, accessors: sizes and bounds
gltf_with(setp(["bufferViews", 0, "byteLength"], POS_LEN + 4096), "runs past the end of buffers[0]",
          "bounds/view_past_buffer_end.gltf")
gltf_with(setp(["bufferViews", 2, "byteOffset"], 2 ** 40), "bufferViews[2].byteOffset = 1099511627776 is not an integer",
          "bounds/view_offset_beyond_cap.gltf")
gltf_with(setp(["bufferViews", 1, "byteOffset"], 2 ** 31 - 8), "runs past the end of buffers[0]",
          "bounds/view_offset_near_2gib.gltf")
gltf_with(setp(["bufferViews", 0, "byteOffset"], -4), "bufferViews[0].byteOffset = -4 is not an integer",
          "bounds/view_offset_negative.gltf")
gltf_with(setp(["buffers", 0, "byteLength"], 2 ** 33), "buffers[0].byteLength = 8589934592 is not an integer",
          "bounds/buffer_length_beyond_cap.gltf")
gltf_with(setp(["buffers", 0, "byteLength"], 2 ** 64 - 1), "buffers[0].byteLength = 18446744073709551615",
          "bounds/buffer_length_uint64_max.gltf")
gltf_with(setp(["buffers", 0, "byteLength"], len(BIN) + 100), "(truncated)", "bounds/buffer_longer_than_file.gltf")
gltf_with(setp(["accessors", 0, "count"], 100), "do not fit in bufferViews[0]", "bounds/accessor_count_too_big.gltf")
gltf_with(setp(["accessors", 0, "count"], 2 ** 62), "accessors[0].count = 4611686018427387904 is not an integer",
          "bounds/accessor_count_huge.gltf")
gltf_with(setp(["accessors", 2, "count"], 2 ** 32 - 1), "do not fit in bufferViews[2]",
          "bounds/accessor_count_uint32_max.gltf")
gltf_with(setp(["accessors", 0, "count"], 0), "accessors[0].count is 0", "bounds/accessor_count_zero.gltf")
gltf_with(setp(["accessors", 0, "count"], 1.5), "accessors[0].count = 1.5 is not an integer",
          "bounds/accessor_count_fraction.gltf")
gltf_with(setp(["accessors", 0, "byteOffset"], 8), "do not fit in bufferViews[0]", "bounds/accessor_offset_past_view.gltf")
gltf_with(setp(["bufferViews", 0, "byteStride"], 4), "is smaller than an element (12 bytes)",
          "bounds/stride_smaller_than_element.gltf")
gltf_with(setp(["bufferViews", 0, "byteStride"], 13), "is not a multiple of 4 in [4, 252]",
          "bounds/stride_unaligned.gltf")
gltf_with(setp(["bufferViews", 0, "byteStride"], 256), "bufferViews[0].byteStride = 256 is not an integer in [0, 252]",
          "bounds/stride_too_large.gltf")
gltf_with(setp(["bufferViews", 0, "byteStride"], 16), "do not fit in bufferViews[0]", "bounds/stride_overruns_view.gltf")
gltf_with(setp(["accessors", 0, "componentType"], 5124), "is not a glTF accessor type", "bounds/accessor_int32.gltf")
gltf_with(setp(["accessors", 0, "type"], "VEC7"), "is not a glTF accessor type", "bounds/accessor_type_unknown.gltf")
gltf_with(setp(["bufferViews", 0, "buffer"], 3), "bufferViews[0].buffer = 3 refers to no buffer",
          "bounds/view_buffer_missing.gltf")

# references between objects
gltf_with(setp(["meshes", 0, "primitives", 0, "attributes", "POSITION"], 17),
          "attributes.POSITION = 17 refers to no accessor", "refs/position_accessor_missing.gltf")
gltf_with(setp(["meshes", 0, "primitives", 0, "indices"], -1), "indices = -1 refers to no accessor",
          "refs/indices_negative.gltf")
gltf_with(setp(["accessors", 2, "bufferView"], 9), "accessors[2].bufferView = 9 refers to no buffer view",
          "refs/accessor_view_missing.gltf")
gltf_with(setp(["nodes", 0, "mesh"], 5), "nodes[0].mesh = 5 refers to no mesh", "refs/node_mesh_missing.gltf")
gltf_with(setp(["nodes", 0, "children"], [4]), "nodes[0].children has 4, which refers to no node",
          "refs/node_child_missing.gltf")
gltf_with(setp(["nodes"], [{"mesh": 0, "children": [1]}, {"children": [0]}]), "the node graph has a cycle",
          "refs/node_cycle.gltf")
gltf_with(setp(["scenes", 0, "nodes"], [2]), "scenes[0].nodes has 2, which refers to no node",
          "refs/scene_node_missing.gltf")
gltf_with(setp(["scene"], 3), "scene = 3 refers to no scene", "refs/default_scene_missing.gltf")
gltf_with(setp(["meshes", 0, "primitives", 0, "material"], 0), "material = 0 refers to no material",
          "refs/material_missing.gltf")

# geometry the reader cannot take
bad_index_bin = binary(triangles=[(0, 2, 1), (3, 1, 2), (0, 1, 3), (0, 3, 7)])[0]
files["geometry/index_out_of_range.bin"] = bad_index_bin
gltf_with(setp(["buffers", 0, "uri"], "index_out_of_range.bin"), "is 7 but the primitive has 4 vertices",
          "geometry/index_out_of_range.gltf")
gltf_with(setp(["accessors", 2, "count"], 11), "has 11 indices, not a multiple of 3",
          "geometry/index_count_not_multiple_of_3.gltf")
nan_bin = binary(positions=[(0.0, 0.0, -1.0), (0.0, float("nan"), 1 / 3)] + POSITIONS[2:])[0]
files["geometry/position_nan.bin"] = nan_bin
gltf_with(setp(["buffers", 0, "uri"], "position_nan.bin"), "has a non-finite coordinate",
          "geometry/position_nan.gltf")
inf_bin = binary(positions=POSITIONS[:3] + [(float("inf"), 0.0, 0.0)])[0]
gltf_with(setp(["buffers", 0, "uri"], "data:application/octet-stream;base64," + base64.b64encode(inf_bin).decode()),
          "has a non-finite coordinate", "geometry/position_inf_embedded.gltf", base=EMBEDDED)
gltf_with(setp(["nodes", 0, "scale"], [1e39, 1e39, 1e39]), "after the node transforms",
          "geometry/scale_overflows_float.gltf")
gltf_with(setp(["meshes", 0, "primitives", 0, "attributes"], {"NORMAL": 1}), "has no POSITION",
          "geometry/missing_position.gltf")
gltf_with(setp(["meshes", 0, "primitives", 0, "mode"], 9), "mode = 9 is not an integer in [0, 6]",
          "geometry/mode_unknown.gltf")
gltf_with(setp(["meshes", 0, "primitives", 0, "mode"], 1), "the file holds no triangles",
          "geometry/lines_only.gltf")
gltf_with(setp(["accessors", 0, "type"], "VEC2"), "only float32 vec3", "geometry/position_vec2.gltf")
gltf_with(setp(["accessors", 0, "sparse"], {"count": 1, "indices": {"bufferView": 2, "componentType": 5126},
                                            "values": {"bufferView": 0}}),
          "sparse indices are float32; they must be uint8, uint16 or uint32", "geometry/sparse_float_indices.gltf")
# The triangle indices 0, 2, 1 as sparse indices: the third does not increase.
gltf_with(setp(["accessors", 0, "sparse"], {"count": 3, "indices": {"bufferView": 2, "componentType": 5123},
                                            "values": {"bufferView": 0}}),
          "sparse: index 2 is 1; sparse indices must increase", "geometry/sparse_indices_not_increasing.gltf")
gltf_with(setp(["accessors", 0, "sparse"], {"count": 5, "indices": {"bufferView": 2, "componentType": 5123},
                                            "values": {"bufferView": 0}}),
          "sparse.count = 5 is not in [1, 4]", "geometry/sparse_count_too_big.gltf")
zero_normal_bin = binary(normals=[(0.0, 0.0, 0.0)] + POSITIONS[1:])[0]
gltf_with(setp(["buffers", 0, "uri"], "data:application/octet-stream;base64," + base64.b64encode(zero_normal_bin).decode()),
          "normal 0 has length 0", "geometry/normal_zero.gltf", base=EMBEDDED)
gltf_with(setp(["extensionsRequired"], ["KHR_draco_mesh_compression"]), "requires the extension KHR_draco_mesh_compression",
          "geometry/draco_required.gltf")

# ---- readable files with defects the reader reports as warnings (GltfWarning) -----------------

warn_files = {}     # relative path -> bytes
warn_expected = {}  # relative path -> {"codes": [...], "message": substring of the first}


def warn_with(change, codes, message, name, base=EMBEDDED):
    doc = copy.deepcopy(base)
    change(doc)
    warn_files[name] = json.dumps(doc, indent=1).encode()
    warn_expected[name] = {"codes": codes, "message": message}


def with_buffer(bin_bytes):
    return setp(["buffers", 0, "uri"], "data:application/octet-stream;base64," + base64.b64encode(bin_bytes).decode())


# Normals of length 2 and 0.5 (worst |n| - 1 = 1), and one just outside the validator's
# tolerance of 0.00674 (|n| = 1.007), and one just inside it (1.006, not reported).
long_normals = [tuple(2 * c for c in POSITIONS[0]), tuple(0.5 * c for c in POSITIONS[1]),
                tuple(1.007 * c for c in POSITIONS[2]), tuple(1.006 * c for c in POSITIONS[3])]
warn_with(with_buffer(binary(normals=long_normals)[0]), ["NORMAL_NOT_UNIT"],
          "accessors[1] (meshes[0].primitives[0] NORMAL): 3 of 4 normals are not unit length "
          "(worst |n| - 1 = 1, element 0); renormalised on read", "warn/normals_not_unit.gltf")
warn_with(lambda d: (d["accessors"][0].pop("min"), d["accessors"][0].pop("max")), ["POSITION_WITHOUT_BOUNDS"],
          "accessors[0] (meshes[0].primitives[0] POSITION) has no min/max", "warn/position_without_bounds.gltf")
warn_with(setp(["accessors", 0, "max"], [1.0, 1.0, 1.0]), ["MAX_MISMATCH"],
          "accessors[0] (meshes[0].primitives[0] POSITION): declared max (1, 1, 1) but the data's max is "
          "(0.816496611, 0.942809045, 0.333333343)", "warn/position_max_mismatch.gltf")
warn_with(setp(["accessors", 0, "min"], [-1.0, -1.0, -1.0]), ["MIN_MISMATCH"],
          "accessors[0] (meshes[0].primitives[0] POSITION): declared min (-1, -1, -1) but the data's min is "
          "(-0.816496611, -0.471404523, -1)", "warn/position_min_mismatch.gltf")
warn_with(setp(["accessors", 1, "max"], [0.5, 0.5, 0.5]), ["MAX_MISMATCH"],
          "accessors[1] (meshes[0].primitives[0] NORMAL): declared max (0.5, 0.5, 0.5)", "warn/normal_max_mismatch.gltf")


def add_lines_primitive(doc):
    doc["meshes"][0]["primitives"].append({"attributes": {"POSITION": 0}, "indices": 2, "mode": 1})


warn_with(add_lines_primitive, ["PRIMITIVE_SKIPPED"],
          "meshes[0].primitives[1] (nodes[0]) is lines (mode 1), which holds no triangles; skipped",
          "warn/lines_skipped.gltf")
warn_with(lambda d: (setp(["accessors", 0, "max"], [1.0, 1.0, 1.0])(d), d["accessors"][0].pop("min"),
                     with_buffer(binary(normals=long_normals)[0])(d)),
          ["POSITION_WITHOUT_BOUNDS", "MAX_MISMATCH", "NORMAL_NOT_UNIT"],
          "accessors[0] (meshes[0].primitives[0] POSITION) has no min/max", "warn/several.gltf")

# URIs
for name, uri, error in [
        ("absolute", "/etc/passwd", "is an absolute path"),
        ("absolute_backslash", "\\\\server\\share\\tetra.bin", "is an absolute path"),
        ("drive_letter", "C:/tetra.bin", "is an absolute (drive) path"),
        ("parent", "../tetra.bin", "escapes the file's folder"),
        ("parent_inside", "sub/../../tetra.bin", "escapes the file's folder"),
        ("parent_percent_encoded", "%2e%2e/tetra.bin", "escapes the file's folder"),
        ("parent_backslash", "..\\tetra.bin", "escapes the file's folder"),
        ("http", "http://example.com/tetra.bin", "uses a scheme"),
        ("file_scheme", "file:///etc/passwd", "uses a scheme"),
        ("shell_expansion", "$(touch${IFS}pwned).bin", "no such file"),
        ("tilde", "~/tetra.bin", "no such file"),
        ("bad_percent", "tetra%zz.bin", "has a malformed %-escape"),
        ("percent_at_end", "tetra.bin%2", "has a malformed %-escape"),
        ("nul", "tetra.bin%00.txt", "contains a NUL character"),
        ("missing_file", "nothere.bin", "no such file"),
        ("folder", ".", "no such file"),
        ("empty", "", "empty URI")]:
    gltf_with(setp(["buffers", 0, "uri"], uri), error, "uri/%s.gltf" % name)
gltf_with(delp(["buffers", 0, "uri"]), "has no uri", "uri/buffer_without_uri.gltf")
gltf_with(setp(["images"], [{"uri": "../secret.png"}]), "images[0].uri: URI '../secret.png' escapes",
          "uri/image_parent.gltf")
gltf_with(setp(["images"], [{"uri": "https://example.com/a.png"}]), "uses a scheme", "uri/image_https.gltf")
payload = base64.b64encode(BIN).decode()
for name, uri, error in [
        ("data_not_base64", "data:application/octet-stream," + payload, "malformed data URI (expected"),
        ("data_bad_character", "data:application/octet-stream;base64," + payload[:8] + "!" + payload[9:],
         "malformed data URI (character 8"),
        ("data_bad_length", "data:application/octet-stream;base64," + payload[:-1], "is not a multiple of 4"),
        ("data_padding_inside", "data:application/octet-stream;base64,AA==" + payload, "malformed data URI (character"),
        ("data_media_type", "data:text/html;base64," + payload, "media type 'text/html'"),
        ("data_too_short", "data:application/octet-stream;base64," + base64.b64encode(BIN[:40]).decode(),
         "holds 40 bytes, byteLength says"),
        ("data_no_comma", "data:application/octet-stream;base64", "malformed data URI (expected")]:
    gltf_with(setp(["buffers", 0, "uri"], uri), error, "uri/%s.gltf" % name, base=EMBEDDED)
files["uri/truncated_bin.bin"] = BIN[:-8]
gltf_with(setp(["buffers", 0, "uri"], "truncated_bin.bin"), "(truncated)", "uri/truncated_bin.gltf")

# the scene reader
def scene_with(change, error, name):
    doc = copy.deepcopy(SCENE)
    change(doc)
    add(name, json.dumps(doc, indent=1), error)

text = json.dumps(SCENE)
add("scene/truncated.json", text[: len(text) // 2], "scene JSON is malformed")
add("scene/empty.json", "", "scene JSON is malformed")
add("scene/not_object.json", "[]", "scene: expected an object")
add("scene/non_finite_number.json", text.replace('"fovy": 45', '"fovy": 1e999'), "scene JSON is malformed")
add("scene/nan_literal.json", text.replace('"fovy": 45', '"fovy": NaN'), "scene JSON is malformed")
add("scene/deep_nesting.json", '{"description": ' + "[" * 100000 + "]" * 100000 + "}", "scene JSON nests deeper than 64 levels")
scene_with(setp(["colour"], [1, 0, 0]), "colour: unknown key", "scene/unknown_top_key.json")
scene_with(setp(["lights", 0, "colour"], [1, 0, 0]), "lights[0].colour: unknown key", "scene/unknown_light_key.json")
scene_with(setp(["camera", "fov"], 45), "camera.fov: unknown key", "scene/unknown_camera_key.json")
scene_with(setp(["image", "width"], "64"), "image.width: expected an integer, got a string", "scene/width_string.json")
scene_with(setp(["image", "width"], 64.5), "image.width: expected an integer", "scene/width_fraction.json")
scene_with(setp(["image", "width"], 10 ** 12), "image.width: 1000000000000 is out of range", "scene/width_huge.json")
scene_with(setp(["image", "height"], 0), "image.height: 0 is outside [1, 16384]", "scene/height_zero.json")
scene_with(setp(["camera", "eye"], [0, 0]), "camera.eye: expected an array of 3 numbers", "scene/eye_two_numbers.json")
scene_with(setp(["camera", "eye"], [0, "0", 3]), "camera.eye[1]: expected a number, got a string", "scene/eye_string.json")
scene_with(setp(["shading"], "toon"), "shading: \"toon\" is not one of", "scene/shading_unknown.json")
scene_with(setp(["two_sided"], 1), "two_sided: expected true or false", "scene/two_sided_number.json")
scene_with(setp(["lights", 0, "spot_cutoff"], 95), "lights[0].spot_cutoff: 95 is outside [0, 90] or 180",
           "scene/spot_cutoff_95.json")
scene_with(setp(["lights", 0, "spot_cutoff"], -1), "lights[0].spot_cutoff: -1 is outside [0, 90] or 180",
           "scene/spot_cutoff_negative.json")
scene_with(setp(["lights", 0, "spot_cutoff"], 179.5), "lights[0].spot_cutoff: 179.5 is outside [0, 90] or 180",
           "scene/spot_cutoff_179_5.json")
scene_with(setp(["lights"], [copy.deepcopy(SCENE["lights"][0]) for _ in range(9)]),
           "lights: 9 lights, at most 8 are allowed", "scene/nine_lights.json")
scene_with(setp(["lights"], {"position": [1, 2, 3, 1]}), "lights: expected an array of lights", "scene/lights_object.json")
scene_with(delp(["lights", 0, "position"]), "lights[0]: a light needs a \"position\"", "scene/light_without_position.json")
scene_with(setp(["lights", 0, "position"], [0, 0, 0, 0]), "lights[0].position: [0, 0, 0, 0]",
           "scene/directional_zero.json")
scene_with(setp(["material", "shininess"], -2), "material.shininess: -2 must be finite and >= 0",
           "scene/shininess_negative.json")
scene_with(setp(["camera", "target"], [0, 0, 3]), "camera.target: [0, 0, 3] equals camera.eye", "scene/target_is_eye.json")
scene_with(setp(["model_matrix"], [0] * 16), "model_matrix: its upper 3x3 is singular", "scene/model_matrix_singular.json")

# ---- writing ------------------------------------------------------------------------------------

valid = {
    "valid/tetra.gltf": json.dumps(EXTERNAL, indent=1).encode(),
    "valid/tetra.bin": BIN,
    "valid/tetra_embedded.gltf": json.dumps(EMBEDDED, indent=1).encode(),
    "valid/tetra.glb": GOOD_GLB,
    "valid/scene.json": json.dumps(SCENE, indent=1).encode(),
}
# Every .gltf that names tetra.bin finds it beside itself.
for name in list(files):
    if name.endswith(".gltf") and b'"tetra.bin"' in files[name]:
        files[os.path.join(os.path.dirname(name), "tetra.bin")] = BIN


def main():
    check = "--check" in sys.argv[1:]
    manifest_path = os.path.join(OUT, "expected.json")
    old = {}
    if os.path.exists(manifest_path):
        with open(manifest_path) as f:
            old = json.load(f)
    manifest = {
        "about": "Each file is a valid file (valid/) with one defect; the reader must reject it "
                 "with an error containing the given text. 'warn' lists readable files whose "
                 "defects must be reported as exactly the given warning codes, the first "
                 "containing 'message' (and be errors with strict). Written by "
                 "tools/make_bad_corpus.py; 'fuzz' lists inputs found by fuzzing "
                 "(tools/fuzz.sh), kept by hand.",
        "gltf": {k: v for k, v in sorted(expected.items()) if not k.startswith("scene/")},
        "scene": {k: v for k, v in sorted(expected.items()) if k.startswith("scene/")},
        "fuzz": old.get("fuzz", {}),
        "warn": dict(sorted(warn_expected.items())),
        "valid": sorted(k for k in valid if not k.endswith(".bin")),
    }
    outputs = dict(files)
    outputs.update(warn_files)
    outputs.update(valid)
    outputs["expected.json"] = (json.dumps(manifest, indent=1, ensure_ascii=False) + "\n").encode()
    stale = []
    for name, data in sorted(outputs.items()):
        path = os.path.join(OUT, name)
        current = open(path, "rb").read() if os.path.exists(path) else None
        if current == data:
            continue
        stale.append(name)
        if not check:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            tmp = path + ".tmp"
            with open(tmp, "wb") as f:
                f.write(data)
            os.replace(tmp, path)
    if check and stale:
        print("make_bad_corpus: out of date: " + ", ".join(stale), file=sys.stderr)
        return 1
    n_bad = len(expected)
    print("make_bad_corpus: %d malformed files (%d glTF/GLB, %d scene), %d valid, %s" % (
        n_bad, len(manifest["gltf"]), len(manifest["scene"]), len(manifest["valid"]),
        "up to date" if not stale else ("checked" if check else "wrote %d" % len(stale))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
