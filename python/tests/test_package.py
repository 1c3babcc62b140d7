"""Tests of the package layer (python/abcd/__init__.py): signatures and
stubs, the call forms it adds (mesh objects, poses left out, masks of either
sign), errors that name the argument, and World.collide's contact callback.
Run by ctest with the package from PYTHONPATH, as test_abcd.py."""
import inspect
import os
import types

import numpy as np
import pytest

import abcd


def moved(x):
    p = np.eye(4)
    p[0, 3] = x
    return p


def test_signatures_are_typed_and_the_stub_ships():
    sig = inspect.signature(abcd.Detector.collide)
    assert list(sig.parameters) == ["self", "meshes_and_poses", "pose_a", "pose_b", "options", "option_values"]
    assert sig.return_annotation == "Result" and sig.parameters["pose_b"].annotation == "PoseLike"
    for f in (abcd.Detector.collide_self, abcd.World.add, abcd.World.collide, abcd.World.set_filter,
              abcd.load_mesh, abcd.validate, abcd.Context.__init__):
        params = list(inspect.signature(f).parameters.values())
        assert params and all(p.annotation is not inspect.Parameter.empty for p in params if p.name != "self"), f
    package = os.path.dirname(abcd.__file__)
    assert os.path.exists(os.path.join(package, "py.typed"))
    stub = open(os.path.join(package, "_abcd.pyi"), encoding="utf-8").read()
    assert "def pairs(self) -> numpy.typing.NDArray[numpy.uint32]" in stub
    assert abcd.__version__.count(".") == 2


def test_poses_may_be_left_out_and_meshes_are_one_object(detector, bunny):
    v, t = bunny
    trimesh_like = types.SimpleNamespace(vertices=v.astype(np.float64), faces=t.astype(np.int64))
    full = detector.collide(v, t, None, v, t, moved(0.3)).pairs.tolist()
    assert len(full) > 100
    same = [
        detector.collide(v, t, v, t, pose_b=moved(0.3)),
        detector.collide(v, t, v, t, moved(0.3)),
        detector.collide(bunny, bunny, pose_b=moved(0.3)),
        detector.collide(bunny, None, bunny, moved(0.3)),
        detector.collide(trimesh_like, v, t, moved(0.3)),
        detector.collide(bunny, trimesh_like, pose_a=None, pose_b=moved(0.3)),
        detector.collide(v, t, moved(-0.3), v, t),
    ]
    for r in same:
        assert r.pairs.tolist() == full
    # No poses at all: the bunny against itself, every triangle touching its copy.
    assert len(detector.collide(bunny, bunny)) > len(full)
    assert detector.collide_self(bunny).pairs.tolist() == detector.collide_self(v, t, None).pairs.tolist()
    abcd.validate(trimesh_like)
    with pytest.raises(abcd.InputError):
        abcd.validate(types.SimpleNamespace(vertices=v, faces=t + len(v)))


def test_the_world_takes_mesh_objects_and_masks_of_either_sign(context, bunny):
    world = abcd.World(context)
    a = world.add(bunny)
    b = world.add(bunny, moved(0.3), True)
    c = world.add_view(bunny, pose=moved(0.6))
    assert len(world) == 3 and world.mesh(c)[0].dtype == np.float32
    world.set_filter(b, group=2, mask=~2)  # everything but group 2
    assert world.filter(b) == (2, 0xFFFFFFFD)
    world.set_filter(c, group=2, mask=-1)
    assert world.filter(c) == (2, 0xFFFFFFFF)
    # b and c are both group 2, and b's mask leaves group 2 out.
    assert world.collide().find(b, c) is None and world.collide().find(a, b) is not None
    with pytest.raises(abcd.InputError, match=r"set_filter\(\): argument 'mask' = 4294967296 does not fit"):
        world.set_filter(a, mask=2**32)
    with pytest.raises(ValueError, match="argument 'group'"):
        world.set_filter(a, group=-(2**31) - 1)
    with pytest.raises(TypeError, match=r"set_filter\(\): argument 'mask' must be an int, got float"):
        world.set_filter(a, mask=1.0)


def test_errors_name_the_function_and_argument(detector, context, bunny):
    v, t = bunny
    with pytest.raises(abcd.InputError, match=r"^collide\(\): argument 'pose_b' must have shape \(4, 4\)"):
        detector.collide(bunny, bunny, pose_b=np.eye(3))
    with pytest.raises(abcd.InputError, match=r"^collide\(\): argument 'pose_a' must be a 4x4 array"):
        detector.collide(v, t, "far", v, t)
    with pytest.raises(TypeError, match=r"collide\(\): missing argument 'triangles_b'"):
        detector.collide(v, t, None, v)
    with pytest.raises(TypeError, match=r"collide\(\): got multiple values for argument 'pose_b'"):
        detector.collide(v, t, None, v, t, None, pose_b=moved(1))
    with pytest.raises(TypeError, match=r"collide_self\(\): 1 positional argument\(s\) too many"):
        detector.collide_self(v, t, None, None)
    with pytest.raises(abcd.InputError, match=r"^add\(\): argument 'triangles' holds the index -1"):
        abcd.World(context).add(v, -t.astype(np.int64))


def three_bunnies(context, bunny):
    """a-b and b-c collide; c is the last object."""
    world = abcd.World(context)
    ids = [world.add(bunny, moved(0.3 * k)) for k in range(3)]
    return world, ids


def test_the_contact_callback_sees_each_pair_and_can_stop_the_frame(context, bunny):
    world, (a, b, c) = three_bunnies(context, bunny)
    whole = world.collide()
    assert [(r.a, r.b) for r in whole.collisions] == [(a, b), (a, c), (b, c)]
    seen = {}

    def keep(i, j, result):
        seen[(i, j)] = result  # kept past the call: the callback's result is its own copy

    frame = world.collide(None, keep)
    assert not frame.stopped and sorted(seen) == [(a, b), (a, c), (b, c)]
    for r in whole.collisions:
        assert seen[(r.a, r.b)].pairs.tolist() == r.result.pairs.tolist()
    calls = []
    stopped = world.collide(callback=lambda i, j, result: calls.append((i, j)) or False)
    assert stopped.stopped and calls == [(a, b)] and [(r.a, r.b) for r in stopped.collisions] == [(a, b)]
    mine = world.collide_object(c, callback=lambda i, j, result: True)
    assert not mine.stopped and [(r.a, r.b) for r in mine.collisions] == [(a, c), (b, c)]
    with pytest.raises(TypeError, match=r"collide\(\): argument 'callback' must be callable or None"):
        world.collide(callback=3)


def test_a_callback_exception_is_raised_after_the_frame(context, bunny):
    world, (a, b, c) = three_bunnies(context, bunny)
    calls = []

    def fails(i, j, result):
        calls.append((i, j))
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        world.collide(callback=fails)
    assert len(calls) == 1  # the exception stopped the frame
    world.set_pose(c, moved(100))  # the world is idle again, and collides as before
    assert [(r.a, r.b) for r in world.collide().collisions] == [(a, b)]


def test_a_callback_cannot_change_the_world(context, bunny):
    world, (a, b, c) = three_bunnies(context, bunny)
    with pytest.raises(abcd.Error, match="World.remove while World.collide"):
        world.collide(callback=lambda i, j, result: world.remove(c))
    assert len(world) == 3
