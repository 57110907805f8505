"""The Python module against the C++ reference: arrays, meshes from numpy, keyword classes,
outputs. (test_python_batch.py: batches.)"""
import os
import warnings

import numpy as np
import pytest

import clshade

from scenes import EXAMPLES, QUAD_POSITIONS, QUAD_TRIANGLES, head_on_scene


def test_example_scene_matches_the_reference():
    scene = clshade.Scene.load(os.path.join(EXAMPLES, "shading_modes.json"))
    cl = clshade.Renderer("cpu")
    ref = clshade.Renderer("reference")
    cl.upload(scene)
    ref.upload(scene)
    a, b = cl.render(), ref.render()
    assert a["colour"].shape == (260, 720, 4) and a["colour"].dtype == np.float32
    assert a["triangle"].dtype == np.uint32
    assert np.array_equal(a["triangle"], b["triangle"])
    assert np.abs(a["colour"] - b["colour"]).max() <= 2 / 255
    assert np.abs(a["depth"] - b["depth"]).max() <= 1e-6
    assert a["pixels_covered"] == b["pixels_covered"] > 0


def test_mesh_from_numpy_arrays_and_extra_outputs():
    scene = head_on_scene(64, 48)
    positions, triangles = QUAD_POSITIONS, QUAD_TRIANGLES
    scene.add_mesh(positions, triangles, diffuse=(1, 0, 0), transform=np.eye(4))
    outputs = ["colour8", "triangle", "object", "barycentric", "normal_eye"]
    cl = clshade.Renderer("cpu", outputs=outputs)
    ref = clshade.Renderer("reference", outputs=outputs)
    cl.upload(scene)
    ref.upload(scene)
    a, b = cl.render(), ref.render()
    assert a["colour8"].shape == (48, 64, 4) and a["colour8"].dtype == np.uint8
    covered = a["triangle"] != 0xFFFFFFFF
    assert covered.sum() == a["pixels_covered"] > 0
    assert set(np.unique(a["triangle"][covered])) <= {0, 1}
    assert np.all(a["object"][covered] == 0)
    assert np.allclose(a["barycentric"][covered].sum(axis=-1), 1.0, atol=1e-4)
    assert np.abs(a["barycentric"] - b["barycentric"]).max() < 2e-3
    assert np.allclose(a["normal_eye"][covered], (0, 0, 1), atol=1e-4)
    # Lit head-on by a white light: red channel = ambient 0.2*0.2 + diffuse 1 -> clamped 1.
    assert np.all(a["colour8"][covered][:, 0] == 255)


def test_bad_input_raises():
    with pytest.raises(clshade.InputError):
        clshade.Scene.load("does-not-exist.json")
    scene = clshade.Scene()
    with pytest.raises(ValueError):
        scene.add_mesh(np.zeros((3, 2), np.float32), np.zeros((1, 3), np.uint32))
    with pytest.raises(ValueError):
        clshade.Renderer("cpu", outputs=["colour", "nonsense"])


def test_wrong_types_raise_and_never_crash():
    """Every function and property with arguments of the wrong type raises TypeError or
    ValueError (clshade.InputError is a ValueError); none crashes the interpreter."""
    scene = clshade.Scene.load(os.path.join(EXAMPLES, "shading_modes.json"))
    renderer = clshade.Renderer("reference")
    renderer.upload(scene)
    camera = clshade.Camera()
    bad = ["x", 3, None, [1, "a", 3], (1, 2), object(), np.zeros((2, 2)), b"bytes", {"a": 1}]
    calls = [
        lambda v: renderer.render(v),
        lambda v: renderer.render_batch(v),
        lambda v: renderer.upload(v),
        lambda v: clshade.Renderer(v),
        lambda v: clshade.Renderer("reference", outputs=v),
        lambda v: clshade.Scene.load(v),
        lambda v: setattr(camera, "eye", v),
        lambda v: setattr(camera, "target", v),
        lambda v: setattr(camera, "up", v),
        lambda v: setattr(camera, "fovy", v),
        lambda v: setattr(scene, "width", v),
        lambda v: setattr(scene, "shading", v),
        lambda v: setattr(scene, "camera", v),
        lambda v: scene.add_light(v),
        lambda v: scene.add_light((0, 0, 1, 0), diffuse=v),
        lambda v: scene.add_mesh(v, np.array([[0, 1, 2]])),
        lambda v: scene.add_mesh(np.zeros((3, 3)), v),
        lambda v: scene.add_mesh(np.zeros((3, 3)), np.array([[0, 1, 2]]), normals=v),
        lambda v: scene.add_mesh(np.zeros((3, 3)), np.array([[0, 1, 2]]), transform=v),
        lambda v: clshade.orbit_cameras(v, 4),
        lambda v: clshade.orbit_cameras(camera, v),
        lambda v: clshade.write_image(v, np.zeros((2, 2, 4), dtype=np.float32)),
        lambda v: clshade.write_image("/nonexistent-folder/x.png", v),
    ]
    for call in calls:
        for v in bad:
            try:
                call(v)  # some values are valid for some arguments (3 as a width)
            except (TypeError, ValueError):
                pass
    # The crash this guards against: a non-camera given to render().
    with pytest.raises(TypeError):
        renderer.render("x")
    with pytest.raises(TypeError):
        camera.eye = "abc"
    with pytest.raises(ValueError):
        camera.eye = (1, 2)


def test_model_files_framing_and_eye_lights():
    duck = "/usr/share/assimp/models/Collada/duck.dae"
    scene = clshade.Scene.model(duck)
    lo, hi, radius = scene.bounds()
    assert all(a < b for a, b in zip(lo, hi)) and radius > 0
    camera = scene.frame(azimuth=90, elevation=0)
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    assert camera.target == pytest.approx(centre, abs=1e-5)
    assert camera.eye[0] > centre[0] and camera.eye[1] == pytest.approx(centre[1], abs=1e-4)
    assert clshade.Scene.load(duck).bounds() == scene.bounds()  # load() takes model files too
    scene.width, scene.height = 64, 48
    scene.add_light((0, 0, 1, 0), space="eye")
    renderer = clshade.Renderer("reference")
    renderer.upload(scene)
    assert renderer.render()["pixels_covered"] > 0
    with pytest.raises(ValueError):
        scene.add_light((0, 0, 1, 0), space="camera")
    with pytest.raises(ValueError):
        clshade.Scene.model(duck, up="z")


def test_vertex_colours_from_numpy():
    # A quad lit head-on (white directional light, default global ambient 0.2, no
    # specular): each pixel is 1.2 x its interpolated colour; one colour everywhere
    # gives exactly that colour, and kernels match the reference.
    scene = head_on_scene(32, 32)
    positions, triangles = QUAD_POSITIONS, QUAD_TRIANGLES
    colours = np.tile(np.array([0.2, 0.5, 0.25, 0.5], dtype=np.float32), (4, 1))
    scene.add_mesh(positions, triangles, colours=colours)
    frames = []
    for device in ("cpu", "reference"):
        r = clshade.Renderer(device)
        r.upload(scene)
        frames.append(r.render())
    for f in frames:
        covered = f["triangle"] != 0xFFFFFFFF
        assert covered.sum() > 0
        assert np.abs(f["colour"][covered] - [0.24, 0.6, 0.3, 0.5]).max() < 1e-6
    with pytest.raises(ValueError, match="colours"):
        scene.add_mesh(positions, triangles, colours=np.zeros((3, 3), dtype=np.float32))


QUAD_UVS = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)


def textured_quad_corners(texture):
    """An unlit quad (emission 1: each pixel is its texel) textured by a clamped 2 x 2
    image, row 0 its top: per device (the kernels, the reference), the colours at the
    quad's corners, [[top left, top right], [bottom left, bottom right]]."""
    scene = head_on_scene(48, 48)
    unlit = clshade.Material(emission=(1, 1, 1), ambient=(0, 0, 0), diffuse=(0, 0, 0, 1))
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, material=unlit, uvs=QUAD_UVS, texture=texture,
                   texture_wrap="clamp_to_edge")
    corners = {}
    for device in ("cpu", "reference"):
        r = clshade.Renderer(device)
        r.upload(scene)
        f = r.render()
        ys, xs = np.nonzero(f["triangle"] != 0xFFFFFFFF)
        top, bottom, left, right = ys.min() + 1, ys.max() - 1, xs.min() + 1, xs.max() - 1
        c = f["colour"]
        corners[device] = np.array([[c[top, left], c[top, right]], [c[bottom, left], c[bottom, right]]])
    return corners


def test_texture_from_numpy():
    # Each corner of the quad shows its own texel exactly, on the kernels and the reference.
    image = np.array([[[1, 0, 0, 1], [0, 1, 0, 1]], [[0, 0, 1, 1], [1, 1, 1, 0.5]]], dtype=np.float32)
    for device, corners in textured_quad_corners(image).items():
        assert np.abs(corners - image).max() < 1e-6, device
    scene = head_on_scene(48, 48)
    with pytest.raises(ValueError, match="uvs too"):
        scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, texture=image)
    with pytest.raises(ValueError, match="texture_wrap"):
        scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, uvs=QUAD_UVS, texture=image, texture_wrap="wrap")
    with pytest.raises(ValueError, match="uvs"):
        scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, uvs=QUAD_UVS[:3])


def test_texture_from_uint8_numpy():
    # A uint8 array is an 8-bit texture (each channel c / 255, stored as bytes), RGBA or
    # RGB (alpha 1).
    image = np.array([[[255, 0, 0, 255], [0, 51, 0, 255]], [[0, 0, 204, 255], [255, 255, 255, 128]]], dtype=np.uint8)
    for texture in (image, image[:, :, :3]):
        expected = image.astype(np.float32) / 255
        if texture.shape[2] == 3:
            expected[:, :, 3] = 1
        for device, corners in textured_quad_corners(texture).items():
            assert np.abs(corners - expected).max() < 1e-6, device
    with pytest.raises(ValueError, match="uint8 or float"):
        head_on_scene(48, 48).add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, uvs=QUAD_UVS, texture=image[:, :, :2])


def test_multisampling_from_python():
    # A quad edge-on to nothing: at 4 samples the colour along its outline blends with
    # the background, coverage says by how much, every sample has its triangle, and the
    # triangle ids stay the pixel centres' (as at one sample).
    scene = head_on_scene(32, 32)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, rotate=(20, 0, 0, 1))
    outputs = ["colour", "triangle", "coverage", "sample_triangle"]
    one = clshade.Renderer("cpu", outputs=outputs)
    one.upload(scene)
    centre = one.render()
    assert scene.samples == 1
    scene.samples = 4
    for device in ("cpu", "reference"):
        r = clshade.Renderer(device, outputs=outputs)
        r.upload(scene)
        f = r.render()
        assert f["sample_triangle"].shape == (32, 32, 4)
        assert set(np.unique(f["coverage"])) <= {0.0, 0.25, 0.5, 0.75, 1.0}
        assert ((f["coverage"] > 0) & (f["coverage"] < 1)).sum() > 0
        assert np.array_equal(f["triangle"], centre["triangle"])
        owned = (f["sample_triangle"] != 0xFFFFFFFF).mean(axis=2)
        assert np.array_equal(owned, f["coverage"])
    with pytest.raises(clshade.InputError, match="samples: 3 is not a sample count"):
        scene.samples = 3


def test_keyword_classes_validate_where_the_value_is_given():
    cam = clshade.Camera(eye=(0, 0, 4), target=(0, 0, 0), fovy=40)
    assert cam.fovy == 40 and "Camera(eye=(0, 0, 4)" in repr(cam)
    with pytest.raises(clshade.InputError, match="camera.target: equals camera.eye"):
        clshade.Camera(eye=(1, 2, 3), target=(1, 2, 3))
    with pytest.raises(clshade.InputError, match=r"camera.fovy: 180 is out of range"):
        cam.fovy = 180
    assert cam.fovy == 40  # a refused value leaves the object as it was
    light = clshade.Light(position=(0, 0, 1, 0), spot_cutoff=30, spot_direction=(0, 0, -1), space="eye")
    assert light.space == "eye" and light.spot_cutoff == 30
    with pytest.raises(clshade.InputError, match="light.spot_cutoff: 95 is out of range"):
        clshade.Light(position=(0, 0, 1, 0), spot_cutoff=95)
    with pytest.raises(clshade.InputError, match="light.attenuation: all three are 0"):
        light.attenuation = (0, 0, 0)
    with pytest.raises(clshade.InputError, match="light space"):
        clshade.Light(space="camera")
    mat = clshade.Material(diffuse=(1, 0, 0), alpha=0.5, shininess=20)
    assert mat.diffuse == (1, 0, 0, 0.5)
    with pytest.raises(clshade.InputError, match="material.shininess: 200 is out of range"):
        clshade.Material(shininess=200)
    with pytest.raises(ValueError, match="emission"):
        clshade.Material(emission=(1, 2))


def test_scene_keywords_reach_the_render():
    # A red quad (own Material, flat) turned by the transform helpers, a blue background,
    # back faces culled; a second light added by keywords; lights read back.
    scene = head_on_scene(32, 32)
    scene.background = (0, 0, 1, 1)
    scene.cull = "back"
    scene.ambient = (0, 0, 0, 1)
    scene.add_light(position=(0, 0, 1, 0), diffuse=(0, 0, 0), specular=(0, 0, 0))
    assert len(scene.lights) == 2 and scene.lights[1].diffuse == (0, 0, 0, 1)
    red = clshade.Material(ambient=(0, 0, 0), diffuse=(1, 0, 0))
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, material=red, shading="flat", scale=(0.5, 0.5, 1))
    r = clshade.Renderer("reference")
    r.upload(scene)
    f = r.render()
    covered = f["triangle"] != 0xFFFFFFFF
    assert 0 < covered.sum() < 32 * 32 // 2  # the half-size quad
    assert np.allclose(f["colour"][covered], (1, 0, 0, 1))
    assert np.allclose(f["colour"][~covered], (0, 0, 1, 1))
    # Turned away by 180 degrees about y: back-facing, culled.
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, material=red, rotate=(180, 0, 1, 0), translate=(0, 0, 0.5))
    r.upload(scene)
    assert (r.render()["triangle"] != 0xFFFFFFFF).sum() == covered.sum()
    with pytest.raises(clshade.InputError, match="not both"):
        scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, translate=(1, 0, 0), transform=np.eye(4))
    with pytest.raises(clshade.InputError, match="cull"):
        scene.cull = "sideways"


def test_render_before_upload_and_read_image(tmp_path):
    with pytest.raises(clshade.InputError, match="no scene uploaded"):
        clshade.Renderer("reference").render()
    img = np.zeros((4, 6, 4), dtype=np.float32)
    img[..., 0] = 1.0
    img[..., 3] = 1.0
    path = str(tmp_path / "red.png")
    clshade.write_image(path, img)
    back = clshade.read_image(path)
    assert back.shape == (4, 6, 4) and back.dtype == np.float32
    assert np.array_equal(back, img)


def test_version():
    assert clshade.__version__ == clshade.version()
    with open(os.path.join(EXAMPLES, "..", "pyproject.toml")) as f:
        assert f'version = "{clshade.__version__}"' in f.read()


def test_load_warnings_reach_the_warnings_module(tmp_path):
    # A mesh file with one zero-area triangle: loading warns (clshade.Warning) and
    # renders the rest; a filter that makes warnings errors raises at the load.
    mesh = tmp_path / "tri.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n")
    scene_file = tmp_path / "scene.json"
    scene_file.write_text('{"objects": [{"mesh": "tri.obj"}]}')
    with pytest.warns(clshade.Warning, match="1 of zero area will be culled"):
        clshade.Scene.load(str(scene_file))
    with pytest.warns(clshade.Warning, match="zero area"):
        clshade.Scene.model(str(mesh))
    with warnings.catch_warnings():
        warnings.simplefilter("error", clshade.Warning)
        with pytest.raises(clshade.Warning):
            clshade.Scene.load(str(scene_file))
    scene = clshade.Scene()
    with pytest.raises(clshade.InputError, match=r"width: 0 is out of range; allowed: \[1, 16384\]"):
        scene.width = 0


def test_outputs_are_handed_over_without_a_copy():
    scene = head_on_scene(16, 8)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES)
    r = clshade.Renderer("cpu", outputs=["colour", "colour8", "depth", "triangle", "normal_eye"])
    r.upload(scene)
    f = r.render()
    for name in ("colour", "colour8", "depth", "triangle", "normal_eye"):
        a = f[name]
        assert not a.flags.owndata and a.base is not None, name  # the frame's own memory
        assert a.flags.c_contiguous and a.flags.writeable, name
    colour = f.pop("colour")
    del f, r  # the array keeps its memory alive
    assert colour.shape == (8, 16, 4) and np.isfinite(colour).all()


def test_stage_times():
    scene = head_on_scene(16, 8)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES)
    for device in ("cpu", "reference"):
        r = clshade.Renderer(device)
        r.upload(scene)
        ms = r.render()["stage_ms"]
        assert set(ms) == {"vertex", "setup", "bin", "raster", "shade"} or device == "reference", ms
        assert all(t >= 0 for t in ms.values())


def test_the_python_examples_run(tmp_path):
    import subprocess
    import sys
    for script, args in [("compute_pipeline.py", ["pipeline.png", "1"]), ("turntable.py", []),
                         ("edges.py", [])]:
        env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(clshade.__file__))))
        run = subprocess.run([sys.executable, os.path.join(EXAMPLES, script)] + args, cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, script + ": " + run.stderr
    assert (tmp_path / "pipeline.png").exists()


def test_every_public_name_has_a_docstring_and_the_classes_a_repr():
    import inspect
    def bare(name, value):
        # pybind11 starts a function's docstring with its signature: more is needed.
        doc = (getattr(value, "__doc__", "") or "").strip()
        return not doc or (doc.startswith(name + "(") and len(doc.splitlines()) < 3)
    undocumented = []
    for name in clshade.__all__:
        obj = getattr(clshade, name)
        if bare(name, obj):
            undocumented.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            undocumented += [name + "." + m for m, v in vars(obj).items() if not m.startswith("_") and bare(m, v)]
    assert undocumented == []
    scene = head_on_scene(32, 24)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES)
    assert repr(scene) == "Scene(width=32, height=24, samples=1, shading='phong', lights=1, objects=1, triangles=2)"
    r = clshade.Renderer("reference", outputs=["colour", "object"])
    assert repr(r) == "Renderer(device='reference (C++)', outputs=['colour', 'object'])"
    assert repr(clshade.Light()).startswith("Light(") and repr(clshade.Material()).startswith("Material(")
