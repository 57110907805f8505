"""PBR materials and asset roots from Python: clshade.Material(model="pbr", ...) renders
the specification's BRDF with sRGB 8-bit colour, and Scene.model/Scene.load take an
asset_root."""
import contextlib
import warnings

import numpy as np
import pytest

import clshade

from scenes import QUAD_POSITIONS, QUAD_TRIANGLES


def test_pbr_material_renders_the_brdf_in_srgb():
    # A white rough dielectric facing a light of diffuse 1 (no specular, no ambient):
    # (1 - F) x 1 with F = 0.04; the 8-bit colour is its sRGB encoding.
    scene = clshade.Scene()
    scene.width = scene.height = 16
    scene.ambient = (0, 0, 0, 1)
    scene.add_light(position=(0, 0, 1, 0), specular=(0, 0, 0))
    white = clshade.Material(model="pbr", base_colour=(1, 1, 1), metallic=0, roughness=1)
    assert white.model == "pbr" and "metallic=0" in repr(white)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, material=white)
    for device in ("reference", "cpu"):
        r = clshade.Renderer(device, outputs=["colour", "colour8"])
        r.upload(scene)
        f = r.render()
        assert np.allclose(f["colour"][8, 8], (0.96, 0.96, 0.96, 1), atol=1e-5)
        srgb = 1.055 * 0.96 ** (1 / 2.4) - 0.055
        assert tuple(f["colour8"][8, 8]) == (round(srgb * 255),) * 3 + (255,)
    with pytest.raises(clshade.InputError, match="material model"):
        clshade.Material(model="phong")
    with pytest.raises(clshade.InputError, match="metallic"):
        clshade.Material(model="pbr", metallic=2)


def test_asset_root_reaches_the_importer(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "textures").mkdir()
    (tmp_path / "textures" / "skin.ppm").write_bytes(b"P6\n1 1\n255\n\xff\x00\x00")
    (tmp_path / "models" / "quad.mtl").write_text("newmtl skin\nKd 1 1 1\nmap_Kd ../textures/skin.ppm\n")
    (tmp_path / "models" / "quad.obj").write_text(
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nusemtl skin\n"
        "f 1/1/1 2/2/1 3/3/1\n")
    model = str(tmp_path / "models" / "quad.obj")
    with pytest.warns(clshade.Warning, match="outside the model's folder"):
        clshade.Scene.model(model)
    with warnings_as_errors():
        clshade.Scene.model(model, asset_root=str(tmp_path))
    (tmp_path / "scene.json").write_text('{"objects": [{"mesh": "models/quad.obj"}]}')
    with warnings_as_errors():
        clshade.Scene.load(str(tmp_path / "scene.json"), asset_root=str(tmp_path))


@contextlib.contextmanager
def warnings_as_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", clshade.Warning)
        yield
