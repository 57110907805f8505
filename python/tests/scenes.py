"""What the Python module's tests (test_python*.py) share: the examples folder, a quad
as numpy arrays, and an empty scene lit head-on."""
import os

import numpy as np

import clshade

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")

QUAD_POSITIONS = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
QUAD_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)


def head_on_scene(width, height):
    """An empty scene of the given size, lit by one white directional light along the view."""
    scene = clshade.Scene()
    scene.width, scene.height = width, height
    scene.add_light((0, 0, 1, 0))
    return scene
