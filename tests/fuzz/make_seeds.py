#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpus (tests/fuzz/corpus/<target>/): small, valid
inputs of each format, and a few near misses, so the fuzzer starts inside the parsers
rather than at their first check. Run once by hand (needs python3-opencv and numpy);
its output is committed, the build never runs it.

    tests/fuzz/make_seeds.py REGIONS_JSON TRACK_REGIONS_JSON

REGIONS_JSON: a synth folder's regions.json at 640x480 (`facsimile synth --sequence
smile --frames 6 --size 640x480 -o S`); TRACK_REGIONS_JSON: `facsimile track
S/frames --regions S/regions.json -o T`'s T/regions.json, cut to its first two frames.
"""
import json
import os
import struct
import sys

import cv2
import numpy as np

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    os.makedirs(os.path.join(here, target), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(here, target, name), mode) as f:
        f.write(data)


def regions(synth_path, track_path):
    synth = json.load(open(synth_path))
    put("regions_json", "synth.json", json.dumps(synth))
    track = json.load(open(track_path))
    track["frames"] = track["frames"][:2]
    put("regions_json", "track.json", json.dumps(track))
    put("regions_json", "huge_number.json", json.dumps(synth).replace("[", "[1e999, ", 1)[:200])
    put("regions_json", "not_object.json", "[[1, 2], [3, 4]]")


def pts():
    rng = np.random.default_rng(1)
    points = rng.uniform(100, 300, (68, 2))
    body = "".join(f"{x:.3f} {y:.3f}\n" for x, y in points)
    put("pts", "ibug68.pts", "version: 1\nn_points: 68\n{\n" + body + "}\n")
    put("pts", "crlf.pts", ("version: 1\nn_points: 68\n{\n" + body + "}\n").replace("\n", "\r\n"))
    put("pts", "short.pts", "version: 1\nn_points: 3\n{\n1 2\n3 4\n5 6\n}\n")


def flo():
    flow = np.arange(4 * 3 * 2, dtype="<f4").reshape(3, 4, 2) / 7.0
    flow[1, 2] = [np.nan, np.inf]
    put("flo", "4x3.flo", b"PIEH" + struct.pack("<ii", 4, 3) + flow.tobytes())
    put("flo", "1x1.flo", b"PIEH" + struct.pack("<ii", 1, 1) + struct.pack("<ff", 0.5, -0.25))
    put("flo", "huge_header.flo", b"PIEH" + struct.pack("<ii", 30000, 30000))


def glb():
    # Two triangles, a texture, one morph target (AU12) and its animation, the extras
    # facsimile writes (its parts and feature points as one JSON text).
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "<f4")
    nrm = np.tile(np.array([0, 0, 1], "<f4"), (4, 1))
    uv = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], "<f4")
    idx = np.array([0, 1, 2, 0, 2, 3], "<u2")
    target = np.array([[0, 0.1, 0]] * 4, "<f4")
    times = np.array([0, 1 / 30, 2 / 30], "<f4")
    weights = np.array([0, 0.5, 1], "<f4")
    png = cv2.imencode(".png", np.full((2, 2, 3), 180, np.uint8))[1].tobytes()
    blobs = [pos, nrm, uv, idx, target, times, weights]
    views, chunk = [], b""
    for blob in [b.tobytes() for b in blobs] + [png]:
        views.append({"buffer": 0, "byteOffset": len(chunk), "byteLength": len(blob)})
        chunk += blob + b"\0" * (-len(blob) % 4)
    acc = lambda v, t, c, n, **k: dict(bufferView=v, componentType=t, count=n, type=c, **k)
    extras = {"parts": [0, 0, 1, 2], "partNames": ["skin", "lip", "eye"], "features": [["nose_tip", 0], ["mouth_left_corner", 1]]}
    doc = {
        "asset": {"version": "2.0", "generator": "facsimile"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
                                     "material": 0, "targets": [{"POSITION": 4}]}],
                    "weights": [0.0], "extras": {"targetNames": ["AU12"], "facsimile": json.dumps(extras)}}],
        "accessors": [acc(0, 5126, "VEC3", 4, min=[0, 0, 0], max=[1, 1, 0]), acc(1, 5126, "VEC3", 4),
                      acc(2, 5126, "VEC2", 4), acc(3, 5123, "SCALAR", 6), acc(4, 5126, "VEC3", 4),
                      acc(5, 5126, "SCALAR", 3, min=[0], max=[2 / 30]), acc(6, 5126, "SCALAR", 3)],
        "bufferViews": views, "buffers": [{"byteLength": len(chunk)}],
        "images": [{"bufferView": 7, "mimeType": "image/png"}], "textures": [{"source": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],
                        "samplers": [{"input": 5, "output": 6, "interpolation": "LINEAR"}]}],
    }
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(chunk), b"BIN\0") + chunk
    put("glb", "quad.glb", struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def images():
    rng = np.random.default_rng(2)
    colour = rng.integers(0, 255, (6, 8, 3), dtype=np.uint8)
    for ext in [".png", ".jpg", ".bmp", ".pgm", ".tif", ".webp"]:
        image = cv2.cvtColor(colour, cv2.COLOR_BGR2GRAY) if ext == ".pgm" else colour
        put("image", "8x6" + ext, cv2.imencode(ext, image)[1].tobytes())
    put("image", "16bit.png", cv2.imencode(".png", colour.astype(np.uint16) * 257)[1].tobytes())
    put("image", "float.tif", cv2.imencode(".tif", colour.astype(np.float32) / 255)[1].tobytes())


def videos():
    rng = np.random.default_rng(3)
    frames = [rng.integers(0, 255, (24, 32, 3), dtype=np.uint8) for _ in range(4)]
    for name, fourcc in [("avc1.mp4", "avc1"), ("mp4v.mp4", "mp4v"), ("mjpg.avi", "MJPG")]:
        path = "/tmp/facsimile_seed_" + name
        writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*fourcc), 25, (32, 24))
        for f in frames:
            writer.write(f)
        writer.release()
        put("video", name, open(path, "rb").read())
        os.remove(path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    regions(sys.argv[1], sys.argv[2])
    pts()
    flo()
    glb()
    images()
    videos()
