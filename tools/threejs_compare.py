#!/usr/bin/python3
"""Compares subdivkit's render of a scene with what three.js shows of the scene's glTF export.

    tools/threejs_compare.py --exe build/bin/subdivkit --scene S.json [--size 192x192]
                             [--workdir DIR] [--control old-mapping] [--json]

Steps: `subdivkit scene S.json -o DIR/scene.glb` (the export), `subdivkit render DIR/scene.glb
--method raster` (our local model, read back from the same file), and tools/threejs_render.mjs
(three.js in headless Chromium: the file's camera, KHR_lights_punctual lights and PBR
materials). Both images are linear (ours is 8-bit linear, three.js's float linear), so they are
compared as they are:

  silhouette   intersection over union of the covered pixels (ours: differs from the
               background; three.js: alpha > 0.5)
  light        the direction, in the image plane, from the silhouette's centroid to the centroid
               of the diffuse light (weights: the diffuse channel), ours against three.js's
  highlight    peak of the specular channel, its position (argmax) and size (pixels at or above
               half the peak)

Diffuse and specular are told apart by the scene's colours: every object's material must have
kd blue = 0 and a grey ks, so blue is the highlight alone and red − blue the diffuse alone
(three.js: the red channel also loses the specular layer's Fresnel share; see README).

--control old-mapping rewrites the exported materials with the mapping this toolkit used before
(roughness (2/(n + 2))^(1/4), specularColorFactor = ks, no ior: F0 = 0.04 ks) to show the
comparison can fail. Exit status: 0 when every check passes, 1 when one fails (each failure one
line starting with FAIL), 2 for bad arguments or a scene the comparison cannot read.
"""

import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# Thresholds: what the mapping achieves, with a margin (README, "three.js"). Measured on
# tests/threejs/sphere.json and four variants (blinn-phong; a point light; shininess 8 and 200):
# IoU 0.9999, light 0.01 deg, peak ratio 0.977-1.042, 0.0-1.4 px apart, size ratio 1.01-1.12.
# The targets were a peak within 25 % at the same place and a similar size.
LIMITS = {
    "silhouette_iou_min": 0.995,
    "light_angle_max_deg": 1.0,
    "peak_ratio_range": (0.9, 1.1),
    "peak_offset_max_px": 2.5,
    "size_ratio_range": (0.85, 1.25),
}


def fail(message, code=2):
    print(f"threejs_compare: {message}", file=sys.stderr)
    sys.exit(code)


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"glTF":
        fail(f"{path}: not a GLB file")
    json_len = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + json_len])
    return doc, data[20 + json_len:]


def write_glb(path, doc, rest):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    body = struct.pack("<I", len(text)) + b"JSON" + text + rest
    with open(path, "wb") as f:
        f.write(b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body)


def old_mapping(doc):
    for m in doc.get("materials", []):
        p = m["extras"]["phong"]
        m["pbrMetallicRoughness"]["roughnessFactor"] = (2.0 / (max(p["shininess"], 0.0) + 2.0)) ** 0.25
        m["extensions"] = {"KHR_materials_specular": {"specularFactor": 1.0, "specularColorFactor": p["ks"]}}
    doc["extensionsUsed"] = [e for e in doc["extensionsUsed"] if e != "KHR_materials_ior"]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip() or r.stdout.strip()}", 1)
    return r.stdout


def read_png(path):
    import matplotlib.image
    img = matplotlib.image.imread(path)  # float in [0, 1] for 8-bit PNGs
    return np.asarray(img[..., :3], dtype=np.float64)


def measures(rgb, covered):
    """Silhouette centroid, diffuse direction, highlight peak/position/size of one image."""
    ys, xs = np.nonzero(covered)
    centre = np.array([xs.mean(), ys.mean()])
    diffuse = np.clip(rgb[..., 0] - rgb[..., 2], 0, None) * covered
    w = diffuse.sum()
    lit = np.array([(diffuse * np.arange(rgb.shape[1])[None, :]).sum() / w,
                    (diffuse * np.arange(rgb.shape[0])[:, None]).sum() / w])
    spec = rgb[..., 2] * covered
    peak = float(spec.max())
    py, px = np.unravel_index(np.argmax(spec), spec.shape)
    size = int((spec >= 0.5 * peak).sum()) if peak > 0 else 0
    return {"centre": centre, "light": lit - centre, "peak": peak, "peak_at": np.array([px, py], float),
            "size": size, "diffuse_peak": float(diffuse.max())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", required=True, help="the subdivkit executable")
    ap.add_argument("--scene", required=True, help="scene JSON (SCENE_FORMAT.md)")
    ap.add_argument("--size", default="192x192", help="WIDTHxHEIGHT")
    ap.add_argument("--workdir", help="keep the files here (default: a temporary folder)")
    ap.add_argument("--control", choices=["old-mapping"], help="negative control (see above)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = ap.parse_args()
    try:
        w, h = (int(v) for v in args.size.split("x"))
    except ValueError:
        fail(f"--size {args.size!r} is not WIDTHxHEIGHT")
    work = args.workdir or tempfile.mkdtemp(prefix="threejs-compare-")
    os.makedirs(work, exist_ok=True)
    glb = os.path.join(work, "scene.glb")
    run([args.exe, "scene", args.scene, "-o", glb])
    doc, rest = read_glb(glb)
    for m in doc.get("materials", []):
        p = m.get("extras", {}).get("phong")
        if p is None or p["kd"][2] != 0 or len(set(p["ks"])) != 1:
            fail(f"{args.scene}: material {m.get('name')} needs kd blue = 0 and a grey ks (see --help)")
    background = np.array(doc["extras"]["subdivkit_scene"]["image"]["background"])
    ours_png = os.path.join(work, "ours.png")
    run([args.exe, "render", glb, "--method", "raster", "--size", f"{w}x{h}", "--ssaa", "1", "-o", ours_png])
    viewer_glb = glb
    if args.control == "old-mapping":
        old_mapping(doc)
        viewer_glb = os.path.join(work, "control.glb")
        write_glb(viewer_glb, doc, rest)
    f32 = os.path.join(work, "three.f32")
    run(["node", os.path.join(HERE, "threejs_render.mjs"), viewer_glb, f32, str(w), str(h)])
    three = np.fromfile(f32, dtype="<f4").reshape(h, w, 4).astype(np.float64)
    ours = read_png(ours_png)

    ours_cov = np.abs(ours - background).max(axis=2) > 1.5 / 255
    three_cov = three[..., 3] > 0.5
    iou = float((ours_cov & three_cov).sum() / max((ours_cov | three_cov).sum(), 1))
    a, b = measures(ours, ours_cov), measures(np.clip(three[..., :3], 0, 1), three_cov)
    cos = float(np.dot(a["light"], b["light"]) / (np.linalg.norm(a["light"]) * np.linalg.norm(b["light"])))
    angle = math.degrees(math.acos(max(-1.0, min(1.0, cos))))
    ratio = b["peak"] / a["peak"] if a["peak"] > 0 else float("inf")
    offset = float(np.linalg.norm(a["peak_at"] - b["peak_at"]))
    size_ratio = b["size"] / a["size"] if a["size"] else float("inf")
    figures = {"silhouette_iou": iou, "light_angle_deg": angle, "peak_ours": a["peak"], "peak_three": b["peak"],
               "peak_ratio": ratio, "peak_offset_px": offset, "size_ours": a["size"], "size_three": b["size"],
               "size_ratio": size_ratio, "diffuse_peak_ours": a["diffuse_peak"],
               "diffuse_peak_three": b["diffuse_peak"], "control": args.control or "none"}
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        print(f"silhouette IoU {iou:.4f}; light direction {angle:.2f} deg apart; highlight peak "
              f"{a['peak']:.3f} (ours) vs {b['peak']:.3f} (three.js), ratio {ratio:.3f}, {offset:.1f} px apart; "
              f"half-peak size {a['size']} vs {b['size']} px ({size_ratio:.2f}); diffuse peak "
              f"{a['diffuse_peak']:.3f} vs {b['diffuse_peak']:.3f}")
    failures = []
    L = LIMITS
    if iou < L["silhouette_iou_min"]:
        failures.append(f"silhouette IoU {iou:.4f} < {L['silhouette_iou_min']}")
    if angle > L["light_angle_max_deg"]:
        failures.append(f"light direction {angle:.2f} deg > {L['light_angle_max_deg']}")
    lo, hi = L["peak_ratio_range"]
    if not lo <= ratio <= hi:
        failures.append(f"peak ratio {ratio:.3f} outside [{lo}, {hi}]")
    if offset > L["peak_offset_max_px"]:
        failures.append(f"highlight {offset:.1f} px from ours > {L['peak_offset_max_px']}")
    lo, hi = L["size_ratio_range"]
    if not lo <= size_ratio <= hi:
        failures.append(f"highlight size ratio {size_ratio:.2f} outside [{lo}, {hi}]")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
