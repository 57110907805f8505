#!/usr/bin/env python3
"""turntable.py: render a turntable of a scene into numpy arrays and save a contact sheet.

    PYTHONPATH=build/python python3 examples/turntable.py [SCENE.json] [sheet.png]
(or after `pip install .`, just python3 examples/turntable.py)."""
import os
import sys

import numpy as np

import clshade

here = os.path.dirname(os.path.abspath(__file__))
scene_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "showcase.json")
out = sys.argv[2] if len(sys.argv) > 2 else "turntable.png"

scene = clshade.Scene.load(scene_path)
scene.width, scene.height = 320, 180
renderer = clshade.Renderer(outputs=["colour"])  # the default device: a GPU if any, else the CPU
renderer.upload(scene)
frames = renderer.render_batch(clshade.orbit_cameras(scene.camera, 12))

# 4 x 3 contact sheet of the float RGBA frames.
rows = [np.concatenate([f["colour"] for f in frames[r * 4:(r + 1) * 4]], axis=1) for r in range(3)]
clshade.write_image(out, np.concatenate(rows, axis=0))
print(f"{len(frames)} views on {renderer.device} -> {out}")
