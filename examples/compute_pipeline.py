#!/usr/bin/env python3
"""compute_pipeline.py: numpy in, frames out, in batches, with no per-frame copies.

A terrain is made from a numpy height field, rendered from 16 cameras per batch into
arrays allocated once (render_into: colour, depth and object ids straight into the
stack), and measured with numpy: each view's covered fraction, the terrain's mean depth
and the share of its pixels on the peaks (a second object). The first batch's views are
written as a 4 x 4 mosaic.

    PYTHONPATH=build/python python3 examples/compute_pipeline.py [mosaic.png] [BATCHES]
(or after `pip install .`, just python3 examples/compute_pipeline.py)."""
import sys
import time
from typing import Dict, List, Tuple

import numpy as np
import numpy.typing as npt

import clshade

out = sys.argv[1] if len(sys.argv) > 1 else "compute_pipeline.png"
batches = int(sys.argv[2]) if len(sys.argv) > 2 else 4
W, H, VIEWS = 256, 160, 16


def height_field(n: int) -> Tuple[npt.NDArray[np.float32], npt.NDArray[np.uint32]]:
    """An n x n grid over [-2, 2]^2 with smooth hills: positions (n*n, 3), triangles."""
    x, z = np.meshgrid(np.linspace(-2, 2, n, dtype=np.float32), np.linspace(-2, 2, n, dtype=np.float32))
    y = 0.35 * np.sin(2.1 * x) * np.cos(1.7 * z) + 0.15 * np.cos(3.3 * x + 1.1 * z)
    positions = np.stack([x, y, z], axis=-1).reshape(-1, 3).astype(np.float32)
    i = np.arange(n - 1)
    a = (i[:, None] * n + i[None, :]).ravel()  # each cell's corner (row, column)
    quads = np.stack([a, a + n, a + n + 1, a + 1], axis=-1).astype(np.uint32)
    triangles = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])  # counter-clockwise from +y
    return positions, triangles


positions, triangles = height_field(97)
peaks = positions[:, 1] > 0.3  # the vertices high up: a second object, for the object ids
peak_triangles = triangles[peaks[triangles].all(axis=1)]

scene = clshade.Scene()
scene.width, scene.height = W, H
scene.background = (0.05, 0.06, 0.09, 1.0)
scene.add_light((0.4, 1.0, 0.3, 0.0), specular=(0.3, 0.3, 0.3))
scene.add_mesh(positions, triangles, diffuse=(0.35, 0.55, 0.25), shading="gouraud")  # normals: smooth
scene.add_mesh(positions, peak_triangles, diffuse=(0.9, 0.9, 0.95), specular=(0.6, 0.6, 0.6), shininess=30,
               translate=(0.0, 0.002, 0.0))  # snow, a hair above the grass
renderer = clshade.Renderer(outputs=["colour8", "depth", "object"])
renderer.upload(scene)

# Arrays allocated once; every batch renders into them.
stack: List[Dict[str, npt.NDArray[np.generic]]] = [
    {"colour8": np.zeros((H, W, 4), np.uint8), "depth": np.zeros((H, W), np.float32),
     "object": np.zeros((H, W), np.uint32)} for _ in range(VIEWS)]
base = clshade.Camera(eye=(0.0, 2.8, 5.4), target=(0.0, 0.0, 0.0), fovy=40.0, near=0.5, far=20.0)

start = time.perf_counter()
for b in range(batches):
    cameras = clshade.orbit_cameras(base, VIEWS, degrees=360.0)
    for c in cameras:  # each batch a little higher
        c.eye = (c.eye[0], c.eye[1] + 0.3 * b, c.eye[2])
    frames = renderer.render_into(cameras, stack)
    objects = np.stack([s["object"] for s in stack])
    depth = np.stack([s["depth"] for s in stack])
    covered = objects != 0xFFFFFFFF
    terrain = objects == 0
    print(f"batch {b}: covered {covered.mean():.3f}, terrain mean depth {depth[terrain].mean():.4f}, "
          f"snow {np.count_nonzero(objects == 1) / max(1, np.count_nonzero(covered)):.3f} of the covered pixels, "
          f"{sum(int(f['pixels_covered']) for f in frames)} pixels covered in all")
    if b == 0:
        rows = [np.concatenate([s["colour8"] for s in stack[r * 4:(r + 1) * 4]], axis=1) for r in range(4)]
        clshade.write_image(out, np.concatenate(rows, axis=0).astype(np.float32) / 255.0)
seconds = time.perf_counter() - start
print(f"{batches * VIEWS} views of {W} x {H} on {renderer.device} in {seconds:.2f} s; mosaic: {out}")
