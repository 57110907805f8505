"""clshade: OpenGL fixed-function (Blinn-Phong) shading on OpenCL devices.

    import clshade
    scene = clshade.Scene.load("examples/showcase.json")
    renderer = clshade.Renderer("cpu", outputs=["colour", "depth", "triangle"])
    renderer.upload(scene)
    frame = renderer.render()          # dict of numpy arrays: colour (H, W, 4), depth, triangle
"""
from ._clshade import (Camera, DeviceError, InputError, Light, Material, Renderer, Scene,  # noqa: F401
                       Warning, orbit_cameras, read_image, run_batch, version, write_image)

__version__ = version()
__all__ = ["Camera", "DeviceError", "InputError", "Light", "Material", "Renderer", "Scene", "Warning",
           "orbit_cameras", "read_image", "run_batch", "version", "write_image"]
