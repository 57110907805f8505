"""The Python module's batches against single renders: render_batch, render_async with
per-view object transforms, render_into numpy arrays, run_batch with a progress callback."""
import os

import numpy as np
import pytest

import clshade

from scenes import EXAMPLES, QUAD_POSITIONS, QUAD_TRIANGLES, head_on_scene


def test_batch_equals_single_renders():
    scene = clshade.Scene.load(os.path.join(EXAMPLES, "materials.json"))
    scene.width, scene.height = 160, 80
    cl = clshade.Renderer("cpu")
    cl.upload(scene)
    cameras = clshade.orbit_cameras(scene.camera, 4)
    frames = cl.render_batch(cameras)
    for cam, f in zip(cameras, frames):
        single = cl.render(cam)
        assert np.array_equal(f["colour"], single["colour"])
        assert np.array_equal(f["triangle"], single["triangle"])
    assert not np.array_equal(frames[0]["colour"], frames[1]["colour"])


def test_render_async_and_per_view_object_transforms():
    scene = head_on_scene(32, 32)
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, scale=(0.25, 0.25, 1))
    r = clshade.Renderer("cpu")
    r.upload(scene)
    cams = [scene.camera, scene.camera]
    moved = np.eye(4, dtype=np.float32)
    moved[0, 3] = 10.0  # translate x by 10: out of view
    batch = r.render_batch(cams, object_transforms=[None, [moved]])
    assert batch[0]["pixels_covered"] > 0 and batch[1]["pixels_covered"] == 0
    pending = r.render_async(cams, object_transforms=[None, [moved]])
    frames = pending.result()
    for a, b in zip(frames, batch):
        assert np.array_equal(a["colour"], b["colour"]) and np.array_equal(a["triangle"], b["triangle"])
    with pytest.raises(clshade.InputError, match="already taken"):
        pending.result()
    with pytest.raises(ValueError, match="1 entries for 2 cameras"):
        r.render_batch(cams, object_transforms=[None])
    with pytest.raises(clshade.InputError, match="transforms for"):
        r.render_batch(cams, object_transforms=[None, [moved, moved]])
    with pytest.raises(ValueError, match=r"object_transforms\[1\]\[0\]: expected a 4x4 array"):
        r.render_batch(cams, object_transforms=[None, [np.eye(3)]])


def test_render_into_numpy_arrays_checked_for_shape_dtype_and_layout():
    scene = head_on_scene(24, 16)
    scene.samples = 4
    scene.add_mesh(QUAD_POSITIONS, QUAD_TRIANGLES, scale=(0.5, 0.5, 1))
    names = ["colour", "colour8", "depth", "triangle", "object", "eye_distance", "normal_eye", "normal_world",
             "barycentric", "coverage", "sample_triangle"]
    r = clshade.Renderer("cpu", outputs=names)
    with pytest.raises(clshade.InputError, match="no scene uploaded"):
        r.render_into([scene.camera], [{}])
    r.upload(scene)
    expect = r.render()
    targets = {"colour": np.zeros((16, 24, 4), np.float32), "colour8": np.zeros((16, 24, 4), np.uint8),
               "depth": np.zeros((16, 24), np.float32), "triangle": np.zeros((16, 24), np.uint32),
               "normal_world": np.zeros((16, 24, 3), np.float32), "coverage": np.zeros((16, 24), np.float32),
               "sample_triangle": np.zeros((16, 24, 4), np.uint32)}
    [frame] = r.render_into([scene.camera], [targets])
    for name, array in targets.items():
        assert np.array_equal(array, expect[name]), name
        assert name not in frame  # it went into the array
    assert np.array_equal(frame["object"], expect["object"])  # no target: in the frame
    assert frame["pixels_covered"] == expect["pixels_covered"]
    bad = [({"colour": np.zeros((16, 24, 4), np.float64)}, r'targets\[0\]\["colour"\]: expected a C-contiguous, '
            r'writeable float32 array of shape \(16, 24, 4\); got float64 \(16, 24, 4\)'),
           ({"depth": np.zeros((24, 16), np.float32)}, r"shape \(16, 24\); got float32 \(24, 16\)"),
           ({"triangle": np.zeros((16, 48), np.uint32)[:, ::2]}, "not C-contiguous"),
           ({"sample_triangle": np.zeros((16, 24, 1), np.uint32)}, r"shape \(16, 24, 4\)"),
           ({"depth": np.zeros((16, 24), np.float32).view()}, None),
           ({"colour9": np.zeros(3)}, 'unknown output "colour9"')]
    for target, message in bad:
        if message is None:
            readonly = target["depth"]
            readonly.flags.writeable = False
            with pytest.raises(ValueError, match="read-only"):
                r.render_into([scene.camera], [target])
            continue
        with pytest.raises(ValueError, match=message):
            r.render_into([scene.camera], [target])
    with pytest.raises(TypeError, match="expected a C-contiguous"):
        r.render_into([scene.camera], [{"depth": [0.0] * 384}])
    with pytest.raises(ValueError, match="1 entries for 2 cameras"):
        r.render_into([scene.camera, scene.camera], [targets])
    # Nothing is written when any target is wrong.
    fresh = np.full((16, 24), 7.0, np.float32)
    with pytest.raises(ValueError, match="colour8"):
        r.render_into([scene.camera], [{"depth": fresh, "colour8": np.zeros((16, 24, 3), np.uint8)}])
    assert (fresh == 7.0).all()
    plain = clshade.Renderer("cpu")
    plain.upload(scene)
    with pytest.raises(clshade.InputError, match=r'targets\[0\]\["object"\]: the renderer does not make this output'):
        plain.render_into([scene.camera], [{"object": np.zeros((16, 24), np.uint32)}])


def test_run_batch_with_a_progress_callback(tmp_path):
    jobs = tmp_path / "jobs.json"
    jobs.write_text('{"jobs": [{"scene": "%s", "output": "f/%%02d.png", "orbit": {"frames": 5}}]}'
                    % os.path.join(os.path.abspath(EXAMPLES), "shading_modes.json").replace("\\", "/"))
    calls = []
    summary = clshade.run_batch(str(jobs), str(tmp_path / "out"), devices=["cpu"], views_per_call=2,
                                progress=lambda done, todo, seconds: calls.append((done, todo, seconds)))
    assert summary["rendered"] == 5 and summary["total"] == 5 and summary["skipped"] == 0
    assert summary["rendered_frames"] == [0, 1, 2, 3, 4]
    assert [c[:2] for c in calls] == [(k, 5) for k in range(1, 6)]
    assert all(b[2] >= a[2] for a, b in zip(calls, calls[1:]))
    assert sorted(os.listdir(tmp_path / "out" / "f")) == ["%02d.png" % k for k in range(5)]
    # Again: every frame is there, nothing to do; then one shard of a forced run.
    assert clshade.run_batch(str(jobs), str(tmp_path / "out"), devices=["cpu"])["skipped"] == 5
    shard = clshade.run_batch(str(jobs), str(tmp_path / "out"), devices=["cpu"], force=True, shard=1, shards=2)
    assert shard["rendered_frames"] == [1, 3]

    # Ctrl-C while the batch runs on its threads.
    import signal
    many = tmp_path / "many.json"
    many.write_text(jobs.read_text().replace('"frames": 5', '"frames": 400'))

    def interrupt(done, todo, seconds):
        if done == 3:
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C, handled by the main thread
    with pytest.raises(KeyboardInterrupt):
        clshade.run_batch(str(many), str(tmp_path / "many"), devices=["cpu"], views_per_call=1, progress=interrupt)
    assert 3 <= len(os.listdir(tmp_path / "many" / "f")) < 400

    def stop(done, todo, seconds):
        raise KeyboardInterrupt("stop here")
    with pytest.raises(KeyboardInterrupt, match="stop here"):
        clshade.run_batch(str(jobs), str(tmp_path / "again"), devices=["cpu"], progress=stop)
    assert len(os.listdir(tmp_path / "again" / "f")) < 5
    with pytest.raises(ValueError, match="shard: expected 0 <= shard < shards, got 2 of 2"):
        clshade.run_batch(str(jobs), str(tmp_path), shard=2, shards=2)
    with pytest.raises(ValueError, match="views_per_call: expected 1..4096, got 0"):
        clshade.run_batch(str(jobs), str(tmp_path), views_per_call=0)
    with pytest.raises(TypeError, match="progress: expected a callable"):
        clshade.run_batch(str(jobs), str(tmp_path), progress=3)
    with pytest.raises(clshade.InputError, match="no-such.json"):
        clshade.run_batch(str(tmp_path / "no-such.json"), str(tmp_path))
