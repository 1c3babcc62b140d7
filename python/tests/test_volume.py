"""Detector.intersection_volume from Python (docs/volume.md, "From Python"):
the call forms of Detector.collide, NumPy arrays over the C++ result, the
library's volume and collide --volume --json's, and the refusal of an open
mesh."""
import json
import subprocess

import numpy as np
import pytest

import abcd

from common import BUNNY, COLLIDE, needs_collide, pose_b


def translated(x, y=0.0, z=0.0):
    p = np.eye(4)
    p[:3, 3] = (x, y, z)
    return p


def cube(lo=0.0, hi=1.0):
    """An axis-aligned cube of 12 outward-facing triangles."""
    v = np.array([[(hi if i & 1 else lo), (hi if i & 2 else lo), (hi if i & 4 else lo)] for i in range(8)])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    t = np.array([tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))], dtype=np.uint32)
    return v, t


def test_the_bunny_pair_gives_a_bracket_arrays_and_wrenches(detector, bunny):
    r = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=64)
    assert isinstance(r, abcd.VolumeResult)
    assert isinstance(r.volume, float) and isinstance(r.lower, float) and isinstance(r.upper, float)
    assert 0.0 < r.lower <= r.volume <= r.upper
    n = len(bunny.positions)
    for g in (r.gradient_a, r.gradient_b):
        assert g.shape == (n, 3) and g.dtype == np.float64
        assert np.isfinite(g).all() and np.abs(g).sum() > 0.0
    # A wrench's force is minus the sum of its mesh's gradient (volume.hpp).
    for g, w in ((r.gradient_a, r.wrench_a), (r.gradient_b, r.wrench_b)):
        assert isinstance(w, abcd.Wrench)
        assert w.force.shape == (3,) and w.torque.shape == (3,) and w.force.dtype == np.float64
        np.testing.assert_allclose(w.force, -g.sum(axis=0), rtol=1e-9, atol=1e-12)
    assert r.roi is not None and r.roi.shape == (2, 3) and (r.roi[0] < r.roi[1]).all()
    assert r.stats["resolution"] == 64 and r.stats["views"] == 3 and r.stats["precision_met"] is True
    assert r.stats["fragments"] > 0 and r.stats["python_bytes_copied"] == 0
    assert "VolumeResult" in repr(r)


def test_the_call_forms_of_collide_give_the_same_volume(detector, bunny):
    v, t = bunny
    forms = [
        detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=32),
        detector.intersection_volume(bunny, None, bunny, pose_b(), resolution=32),
        detector.intersection_volume(v, t, v, t, pose_b(), resolution=32),
        detector.intersection_volume(v, t, None, v, t, pose_b(), options=abcd.VolumeOptions(resolution=32)),
        detector.intersection_volume(v.astype(np.float64), t.astype(np.int64), None, v, t, pose_b(), resolution=32),
    ]
    for r in forms[1:]:
        assert (r.volume, r.lower, r.upper) == (forms[0].volume, forms[0].lower, forms[0].upper)
        np.testing.assert_array_equal(r.gradient_b, forms[0].gradient_b)
    # Converted input is said, as collide's stats say it.
    assert forms[-1].stats["python_bytes_copied"] > 0


def test_two_cubes_hold_their_overlap_and_its_gradient(detector):
    v, t = cube()
    r = detector.intersection_volume(v, t, v, t, translated(0.5, 0.25), resolution=64)
    exact = 0.5 * 0.75 * 1.0
    assert r.lower <= exact <= r.upper
    assert abs(r.volume - exact) < 0.01 * exact
    # Moving B along +x shrinks the overlap by 0.75 a unit: B's force pushes it on along +x.
    assert r.wrench_b.force[0] > 0.0 and r.wrench_a.force[0] < 0.0
    assert abs(r.wrench_b.force[0] - 0.75) < 0.05


def test_options_keywords_and_gradient_off(detector, bunny):
    o = abcd.VolumeOptions(resolution=16, precision=0.2, max_resolution=256)
    assert (o.resolution, o.precision, o.max_resolution, o.gradient) == (16, 0.2, 256, True)
    assert o.about_a is None
    o.about_a = [1.0, 2.0, 3.0]
    np.testing.assert_array_equal(o.about_a, [1.0, 2.0, 3.0])
    assert set(o.as_dict()) == {"resolution", "precision", "max_resolution", "gradient", "max_memory_mib",
                                "about_a", "about_b"}
    assert "VolumeOptions(" in repr(o)
    r = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), options=o)
    assert r.stats["rounds"] > 1 and r.stats["resolution"] > 16 and r.stats["precision_met"] is True
    assert (r.upper - r.lower) / r.volume <= 0.2
    # Torque about another point: the same force, a different torque.
    here = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=32)
    there = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=32, about_a=[10.0, 0.0, 0.0])
    np.testing.assert_allclose(there.wrench_a.force, here.wrench_a.force)
    assert not np.allclose(there.wrench_a.torque, here.wrench_a.torque)
    bare = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=32, gradient=False)
    assert bare.gradient_a.shape == (0, 3) and bare.gradient_b.shape == (0, 3)
    # Without the gradient one view is enough; both brackets hold the exact volume, so they meet.
    assert bare.stats["views"] == 1
    assert max(bare.lower, here.lower) <= min(bare.upper, here.upper)


def test_apart_is_zero_without_a_roi(detector, bunny):
    r = detector.intersection_volume(bunny, bunny, pose_b=translated(30.0))
    assert r.volume == r.lower == r.upper == 0.0
    assert r.roi is None
    assert r.gradient_a.shape == (len(bunny.positions), 3) and not r.gradient_a.any()


def test_bad_options_and_open_meshes_are_refused(detector):
    with pytest.raises(TypeError, match="unknown volume option 'resolutoin'"):
        abcd.VolumeOptions(resolutoin=64)
    with pytest.raises(abcd.InputError, match="resolution=4 is outside 8..4096"):
        abcd.VolumeOptions(resolution=4)
    with pytest.raises(abcd.InputError, match="about_a must be 3 numbers"):
        abcd.VolumeOptions(about_a=[1.0, 2.0])
    o = abcd.VolumeOptions()
    with pytest.raises(abcd.InputError):
        o.max_resolution = 4
    assert o.max_resolution == 1024  # a refused change leaves it as it was
    v, t = cube()
    with pytest.raises(abcd.InputError, match=r"mesh 'a' is not a closed.*3 boundary edges in one triangle only"):
        detector.intersection_volume(v, t[:-1], v, t, translated(0.5))
    with pytest.raises(abcd.InputError, match="inconsistent orientation"):
        flipped = t.copy()
        flipped[0] = flipped[0][::-1]
        detector.intersection_volume(v, t, v, flipped, translated(0.5))
    with pytest.raises(TypeError, match="missing argument 'vertices_b'"):
        detector.intersection_volume(v, t)


@needs_collide
def test_the_volume_is_collide_volume_json(detector, bunny):
    cli = json.loads(subprocess.run([COLLIDE, BUNNY, BUNNY, "--rotate-b", "40,0,1,0", "--translate-b", "0.4,0.05,0.1",
                                     "--volume", "--volume-resolution", "64", "--json"],
                                    check=True, capture_output=True, text=True).stdout)["volume"]
    r = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=64)
    assert r.volume == pytest.approx(cli["volume"], rel=1e-12)
    assert r.lower == pytest.approx(cli["lower"], rel=1e-12) and r.upper == pytest.approx(cli["upper"], rel=1e-12)
    np.testing.assert_allclose(r.gradient_a, np.array(cli["gradient_a"]), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r.wrench_b.torque, cli["wrench_b"]["torque"], rtol=1e-9, atol=1e-12)
    assert set(cli["stats"]) <= set(r.stats)
    for key in ("resolution", "views", "fragments", "boundary_samples"):
        assert r.stats[key] == cli["stats"][key], key


def test_a_world_gives_each_colliding_pair_its_volume(context, detector, bunny):
    world = abcd.World(context)
    a = world.add(bunny)
    far = world.add(bunny, translated(10.0))
    b = world.add(bunny, pose_b())
    frame = world.collide()
    volumes = world.intersection_volumes(frame, resolution=64)
    assert [(v.a, v.b) for v in volumes] == [(a, b)]
    alone = detector.intersection_volume(bunny, bunny, pose_b=pose_b(), resolution=64)
    assert volumes[0].result.volume == alone.volume
    assert volumes[0].result.upper == alone.upper
    np.testing.assert_array_equal(volumes[0].result.gradient_b, alone.gradient_b)
    assert far not in (volumes[0].a, volumes[0].b)
