"""A minimal, independent GLB reader for the tests (pure Python: struct, json, numpy).

It reads what the glTF 2.0 specification says a GLB holds, without going through subdivkit,
so the tests can check files written by the CLI and by the bindings against a second reader.
Only what the tests need: the first mesh's first triangle primitive, float32 attributes,
uint8/16/32 indices, no sparse accessors.
"""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np

_COMPONENT = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def read_glb(path: str | Path) -> tuple[dict, dict[str, np.ndarray]]:
    """(the JSON document, {"POSITION": (n, 3), "NORMAL": (n, 3) if present,
    "indices": (m, 3)}) of a GLB file."""
    data = Path(path).read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data), "not a GLB 2.0 file"
    json_len, json_type = struct.unpack_from("<II", data, 12)
    assert json_type == 0x4E4F534A, "first chunk is not JSON"
    doc = json.loads(data[20:20 + json_len])
    offset = 20 + json_len
    binary = b""
    if offset < len(data):
        bin_len, bin_type = struct.unpack_from("<II", data, offset)
        assert bin_type == 0x004E4942, "second chunk is not BIN"
        binary = data[offset + 8:offset + 8 + bin_len]

    def accessor(i: int) -> np.ndarray:
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        dtype = np.dtype(_COMPONENT[a["componentType"]])
        width = _WIDTH[a["type"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = view.get("byteStride", dtype.itemsize * width)
        assert stride == dtype.itemsize * width, "interleaved data is not supported here"
        out = np.frombuffer(binary, dtype=dtype, count=a["count"] * width, offset=start)
        return out.reshape(a["count"], width) if width > 1 else out

    prim = doc["meshes"][0]["primitives"][0]
    assert prim.get("mode", 4) == 4, "not triangles"
    arrays = {name: accessor(i) for name, i in prim["attributes"].items()
              if name in ("POSITION", "NORMAL")}
    if "indices" in prim:
        arrays["indices"] = accessor(prim["indices"]).astype(np.int64).reshape(-1, 3)
    else:
        arrays["indices"] = np.arange(len(arrays["POSITION"]), dtype=np.int64).reshape(-1, 3)
    return doc, arrays
