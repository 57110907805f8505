#!/usr/bin/env python3
"""edges.py: the same corner of a scene at 1 and at 8 samples per pixel, side by side
and magnified, to show what multisampling does to edges.

    PYTHONPATH=build/python python3 examples/edges.py [SCENE.json] [out.png]
(or after `pip install .`, just python3 examples/edges.py)."""
import os
import sys

import numpy as np
import numpy.typing as npt

import clshade

here = os.path.dirname(os.path.abspath(__file__))
scene_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "showcase.json")
out = sys.argv[2] if len(sys.argv) > 2 else "edges.png"

scene = clshade.Scene.load(scene_path)
renderer = clshade.Renderer(outputs=["colour"])


def corner(samples: int) -> npt.NDArray[np.float32]:
    """The crop at `samples` samples per pixel, each pixel 6 x 6."""
    scene.samples = samples
    renderer.upload(scene)
    colour = renderer.render()["colour"]
    crop = colour[250:310, 300:380]
    return np.repeat(np.repeat(crop, 6, axis=0), 6, axis=1)


gap = np.ones((360, 12, 4), dtype=np.float32)
clshade.write_image(out, np.concatenate([corner(1), gap, corner(8)], axis=1))
print(f"1 and 8 samples per pixel on {renderer.device} -> {out}")
