"""Tests of the Python package (python/abcd/__init__.py over
python/abcd_module.cpp), run by ctest.

The package comes from PYTHONPATH (build/python), the bundled data from
ABCD_DATA_DIR and collide from ABCD_COLLIDE_EXE (python/CMakeLists.txt sets
all three); the tests that need collide are skipped without it.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import abcd

from common import BUNNY, COLLIDE, DATA, needs_collide, pose_b


def collide_json(*extra):
    out = subprocess.run([COLLIDE, BUNNY, BUNNY, "--rotate-b", "40,0,1,0", "--translate-b", "0.4,0.05,0.1",
                          "--json", *extra], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


@needs_collide
@pytest.mark.parametrize("mode", ["fast", "conservative"])
def test_pairs_segments_and_stats_are_those_of_collide_json(detector, bunny, mode):
    cli = collide_json("--mode", mode)
    v, t = bunny
    r = detector.collide(v, t, None, v, t, pose_b(), mode=mode)
    assert len(cli["pairs"]) > 100
    assert r.pairs.shape == (len(cli["pairs"]), 2) and r.pairs.dtype == np.uint32
    assert r.pairs.tolist() == cli["pairs"]
    assert r.segments.shape == (len(r.pairs), 2, 3) and r.segments.dtype == np.float64
    np.testing.assert_allclose(r.segments, np.array(cli["segments"]), rtol=0, atol=1e-12)
    # The same names (those collide adds about the context aside), the same counts.
    assert set(cli["stats"]) - {"renderer", "platform"} <= set(r.stats)
    for key in ("views", "resolution", "width", "height", "axis", "fragments", "pcs", "pcs_unique", "collisions"):
        assert r.stats[key] == cli["stats"][key], key
    assert r.stats["collisions"] == len(r.pairs)


@needs_collide
def test_normals_and_first_contact_are_those_of_collide_json(detector, bunny):
    v, t = bunny
    cli = collide_json("--mode", "conservative", "--normals")
    r = detector.collide(v, t, None, v, t, pose_b(), mode="conservative", normals=True)
    assert r.pairs.tolist() == cli["pairs"]
    np.testing.assert_allclose(r.normals, np.array(cli["normals"]), rtol=0, atol=1e-12)
    cli = collide_json("--mode", "conservative", "--first-contact")
    first = detector.collide(v, t, None, v, t, pose_b(), mode="conservative", first_contact=True)
    assert len(cli["pairs"]) == 1 and first.pairs.tolist() == cli["pairs"]


@needs_collide
def test_collide_self_matches_collide_self_json(detector, bunny):
    out = subprocess.run([COLLIDE, BUNNY, "--self", "--json", "--mode", "conservative"], check=True,
                         capture_output=True, text=True)
    cli = json.loads(out.stdout)
    v, t = bunny
    r = detector.collide_self(v, t, mode="conservative")
    assert r.pairs.tolist() == cli["pairs"]
    assert r.stats["pcs_unique"] == cli["stats"]["pcs_unique"]


def crossing_triangles():
    """Two triangles that cross along x = 0..0.5 on the line y = 0, z = 0, sharing no vertex."""
    v = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0],          # in the plane z = 0
                  [0, 0, -1], [0, 0, 1], [0.5, 0, 0]], dtype=np.float32)  # in the plane y = 0
    return v, np.array([[0, 1, 2], [3, 4, 5]], dtype=np.uint32)


def test_collide_self_finds_two_crossing_triangles_and_their_segment(detector):
    v, t = crossing_triangles()
    r = detector.collide_self(v, t, mode="conservative")
    assert r.pairs.tolist() == [[0, 1]]
    ends = sorted(map(tuple, r.segments[0].tolist()))
    np.testing.assert_allclose(ends, [(0, 0, 0), (0.5, 0, 0)], atol=1e-12)
    # Moved, the segment is in world coordinates.
    pose = np.eye(4)
    pose[:3, 3] = (10, 20, 30)
    moved = detector.collide_self(v, t, pose, mode="conservative")
    np.testing.assert_allclose(sorted(map(tuple, moved.segments[0].tolist())),
                               [(10, 20, 30), (10.5, 20, 30)], atol=1e-12)


def test_poses_are_row_major_math_matrices(detector, bunny):
    v, t = bunny
    far = np.eye(4)
    far[0, 3] = 100.0  # translation in the last column
    r = detector.collide(v, t, None, v, t, far)
    assert len(r.pairs) == 0 and r.stats["views"] == 0
    # Its transpose has the translation in the last row: not affine, refused.
    with pytest.raises(abcd.InputError, match="not affine"):
        detector.collide(v, t, None, v, t, far.T)
    # A list of lists is a pose too; None is the identity.
    assert detector.collide(v, t, np.eye(4).tolist(), v, t, pose_b()).pairs.tolist() == \
        detector.collide(v, t, None, v, t, pose_b()).pairs.tolist()
    with pytest.raises(abcd.InputError, match=r"collide\(\): argument 'pose_b' must have shape \(4, 4\), got \(3, 3\)"):
        detector.collide(v, t, None, v, t, np.eye(3))


def test_layouts_the_library_reads_pass_without_a_copy(detector, bunny):
    v, t = bunny
    assert v.dtype == np.float32 and t.dtype == np.uint32 and v.flags.c_contiguous
    expected = detector.collide(v, t, None, v, t, pose_b())
    assert expected.stats["python_bytes_copied"] == 0
    wide = np.zeros((len(v), 7), dtype=np.float64)
    wide[:, 2:5] = v  # a column slice of a wider float64 array: rows 56 bytes apart
    tri_wide = np.zeros((len(t), 4), dtype=np.uint16)
    tri_wide[:, 1:] = t
    layouts = [
        (v.astype(np.float64), t),   # float64 (exactly the float32 values)
        (wide[:, 2:5], t),           # strided rows
        (v, t.astype(np.int32)),     # int32, all non-negative: the same bits as uint32
        (v, t.astype(np.uint16)),    # 16-bit indices
        (v, t.astype(np.int16)),
        (v, tri_wide[:, 1:]),        # strided 16-bit rows
    ]
    for va, ta in layouts:
        r = detector.collide(va, ta, None, va, ta, pose_b())
        assert r.stats["python_bytes_copied"] == 0, (va.dtype, ta.dtype, va.strides, ta.strides)
        assert r.pairs.tolist() == expected.pairs.tolist()


def test_other_layouts_are_converted_once_with_the_same_pairs(detector, bunny):
    v, t = bunny
    expected = detector.collide(v, t, None, v, t, pose_b()).pairs.tolist()
    n, m = len(v), len(t)
    layouts = [
        (v, t.astype(np.int64), m * 12),                      # int64 (NumPy's default) -> uint32, range-checked
        (np.asfortranarray(v), t, n * 24),                    # column-major -> float64 rows
        (v.astype(">f4"), t, n * 24),                         # byte-swapped
        (v, np.asfortranarray(t), m * 12),                    # column-major indices -> uint32 rows
        # Lists: NumPy makes a float64 array (read as it is) and an int64 one (then uint32).
        (v.tolist(), t.tolist(), n * 24 + m * 24 + m * 12),
    ]
    for va, ta, copied in layouts:
        r = detector.collide(va, ta, None, v, t, pose_b())
        assert r.pairs.tolist() == expected
        assert r.stats["python_bytes_copied"] == copied
    # The library's own count (posed positions in doubles, and indices it
    # repacks: uint16 ones) is apart from the binding's.
    r = detector.collide(v, t, None, v, t, pose_b())
    assert r.stats["bytes_copied"] > 0 and r.stats["python_bytes_copied"] == 0
    r16 = detector.collide(v, t.astype(np.uint16), None, v, t, pose_b())
    assert r16.stats["bytes_copied"] == r.stats["bytes_copied"] + m * 12
    assert r16.stats["python_bytes_copied"] == 0


def test_results_own_their_arrays(context, bunny):
    v, t = bunny
    det = abcd.Detector(context)
    r = det.collide(v, t, None, v, t, pose_b())
    pairs, segments = r.pairs.copy(), r.segments.copy()
    # Views over the C++ result: alive after the result object, the detector
    # and other queries are gone.
    p, s = r.pairs, r.segments
    del r, det
    other = abcd.Detector(context).collide(v, t, None, v, t, np.eye(4))
    assert len(other.pairs) > 0
    assert np.array_equal(p, pairs) and np.array_equal(s, segments)
    assert p.base is not None  # a view, not a copy


def test_input_errors_carry_the_library_message(detector, bunny):
    v, t = bunny
    with pytest.raises(abcd.InputError, match=r"collide\(\): argument 'vertices_a' must have shape \(n, 3\).*got \(1839, 2\)"):
        detector.collide(v[:, :2], t, None, v, t, None)
    with pytest.raises(abcd.InputError, match="argument 'triangles_b' must hold integer vertex indices"):
        detector.collide(v, t, None, v, t.astype(np.float32), None)
    bad = t.astype(np.int64)
    bad[7, 1] = -1
    with pytest.raises(abcd.InputError, match="argument 'triangles_a' holds the index -1"):
        detector.collide(v, bad, None, v, t, None)
    bad[7, 1] = 2**33
    with pytest.raises(abcd.InputError, match="holds the index 8589934592"):
        detector.collide(v, bad, None, v, t, None)
    # The library's own checks, its message as it is.
    big = t.copy()
    big[3, 0] = len(v)
    with pytest.raises(abcd.InputError, match="triangle 3 has index 1839 but there are 1839 vertices"):
        detector.collide(v, big, None, v, t, None)
    with pytest.raises(abcd.InputError, match=r"option resolution=5000 is outside 0\.\.4096"):
        detector.collide(v, t, None, v, t, None, resolution=5000)
    # An abcd.InputError is an abcd.Error, a ValueError and a RuntimeError.
    with pytest.raises(ValueError):
        detector.collide(v, t, None, v, t, None, views=2)
    assert issubclass(abcd.InputError, abcd.Error) and issubclass(abcd.Error, RuntimeError)
    with pytest.raises(abcd.InputError, match="option mode='slow' is not one of 'fast', 'conservative'"):
        detector.collide(v, t, None, v, t, None, mode="slow")
    with pytest.raises(TypeError, match="unknown option 'resoluton'"):
        detector.collide(v, t, None, v, t, None, resoluton=64)
    with pytest.raises(abcd.InputError, match="no such file"):
        abcd.load_mesh(os.path.join(DATA, "no-such-mesh.obj"))


def test_options_object_and_keywords(detector, bunny):
    v, t = bunny
    o = abcd.Options(mode="conservative", resolution=64)
    assert o.mode == "conservative" and o.resolution == 64 and o.eps is None
    r = detector.collide(v, t, None, v, t, pose_b(), options=o)
    assert r.stats["resolution"] == 64
    # A keyword overrides the options object for this call only.
    assert detector.collide(v, t, None, v, t, pose_b(), options=o, resolution=32).stats["resolution"] == 32
    assert o.resolution == 64
    with pytest.raises(abcd.InputError, match="max_passes=0"):
        o.max_passes = 0
    assert o.max_passes == 64  # unchanged
    o.eps = 1e-3
    assert o.as_dict()["eps"] == 1e-3


def test_gil_is_released_during_a_query(detector, bunny):
    v, t = bunny
    steps = []  # the times at which a spinning thread ran
    stop = False

    def spin():
        while not stop:
            steps.append(time.perf_counter())

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        time.sleep(0.01)
        start = time.perf_counter()
        r = detector.collide(v, t, None, v, t, pose_b(), mode="conservative", resolution=256)
        end = time.perf_counter()
    finally:
        stop = True
        thread.join()
    # With the GIL held through the query, spin() could run only at its ends
    # (a switch interval, 5 ms, around the call): none in its middle half.
    quarter = (end - start) / 4
    assert end - start > 0.04, "the query is too short for the check"
    middle = [x for x in steps if start + quarter < x < end - quarter]
    assert len(middle) > 100, len(middle)


def test_a_detector_is_refused_on_another_thread(detector, bunny):
    v, t = bunny
    caught = []

    def query():
        try:
            detector.collide(v, t, None, v, t, pose_b())
        except abcd.Error as e:
            caught.append(str(e))

    thread = threading.Thread(target=query)
    thread.start()
    thread.join()
    assert caught == ["Detector::collide: its Context is not current on this thread (make it current there, "
                      "or give each thread its own Context and Detector)"], caught
    # The context's own thread goes on as before.
    assert len(detector.collide(v, t, None, v, t, pose_b()).pairs) > 0


def test_load_mesh(bunny):
    assert bunny.positions.shape == (1839, 3) and bunny.triangles.shape == (3674, 3)
    assert bunny.report == {"meshes": 1, "polygons_split": 0, "points_and_lines": 0, "degenerate_triangles": 0}
    v, t = bunny
    assert np.shares_memory(v, bunny.positions)  # views over the loaded mesh, not copies
    assert int(t.max()) == len(v) - 1


def test_world_collides_like_the_detector(context, detector, bunny):
    v, t = bunny
    world = abcd.World(context)
    a = world.add(v, t)
    b = world.add(v, t, pose_b())
    far = np.eye(4)
    far[0, 3] = 100.0
    c = world.add(v, t, far)
    assert len(world) == 3
    frame = world.collide(mode="conservative")
    assert frame.box_pairs == 1
    assert [(r.a, r.b) for r in frame.collisions] == [(a, b)]
    expected = detector.collide(v, t, None, v, t, pose_b(), mode="conservative")
    assert frame.collisions[0].result.pairs.tolist() == expected.pairs.tolist()
    assert frame.stats["collisions"] == len(expected.pairs)

    world.set_pose(c, pose_b())
    assert len(world.collide(mode="conservative").collisions) == 3  # a-b, a-c, b-c (the same place)
    world.remove(c)
    with pytest.raises(abcd.Error):
        world.set_pose(c, None)

    # Deformation: B's vertices moved 50 along x collide no more.
    moved = v + np.float32(50.0)
    world.set_positions(b, moved)
    assert world.collide().collisions == []
    mv, mt = world.mesh(b)
    assert np.array_equal(mv, moved) and np.array_equal(mt, t)

    # Self-collision of two crossing triangles.
    cv, ct = crossing_triangles()
    s = world.add(cv + 1000.0, ct, self_collision=True)
    frame = world.collide(mode="conservative")
    assert [(r.a, r.b, r.result.pairs.tolist()) for r in frame.collisions] == [(s, s, [[0, 1]])]
    # Fracture: one triangle left cannot collide with itself.
    world.set_triangles(s, ct[:1])
    assert world.collide(mode="conservative").collisions == []
    world.set_self_collision(s, False)
    world.set_triangles(s, ct)
    assert world.collide(mode="conservative").collisions == []


def test_context_platform_names():
    with pytest.raises(abcd.InputError, match="platform='gpu' is not one of 'auto', 'device', 'surfaceless'"):
        abcd.Context(platform="gpu")


def test_llvmpipe_renders_on_the_calling_thread_by_default(context):
    if not context.renderer.startswith("llvmpipe"):
        assert context.renderer_threads == -1
        return
    assert context.renderer_threads == int(os.environ.get("LP_NUM_THREADS") or 0)


def test_the_readme_example_runs_as_written():
    root = os.path.abspath(os.path.join(DATA, ".."))
    readme = open(os.path.join(root, "README.md"), encoding="utf-8").read()
    section = readme[readme.index("\n## Python\n"):]
    code = section[section.index("```python\n") + len("```python\n"):section.index("\n```\n")]
    assert len(code.splitlines()) <= 10
    out = subprocess.run(["/usr/bin/python3" if os.path.exists("/usr/bin/python3") else "python3", "-c", code],
                         cwd=root, check=True, capture_output=True, text=True).stdout
    # Conservative mode finds all 987 intersecting pairs of the bundled pair (README's quick start).
    assert out.startswith("987 pairs; the first [   1 3546] meets along [["), out
    assert "complete: True" in out


def test_normals_and_first_contact(detector, bunny):
    v, t = bunny
    full = detector.collide(v, t, None, v, t, pose_b(), mode="conservative")
    assert full.normals.shape == (0, 2, 3)
    r = detector.collide(v, t, None, v, t, pose_b(), mode="conservative", normals=True)
    assert r.pairs.tolist() == full.pairs.tolist()
    assert r.normals.shape == (len(r.pairs), 2, 3)
    np.testing.assert_allclose(np.linalg.norm(r.normals, axis=2), 1.0, atol=1e-9)
    # Normal a is perpendicular to triangle a's edges in world coordinates (A is not moved).
    corners = v[t[r.pairs[:, 0]]].astype(np.float64)
    edges = corners[:, 1:] - corners[:, :1]
    dots = np.einsum("kij,kj->ki", edges, r.normals[:, 0]) / np.linalg.norm(edges, axis=2)
    assert np.abs(dots).max() < 1e-5
    first = detector.collide(v, t, None, v, t, pose_b(), mode="conservative", first_contact=True)
    assert len(first.pairs) == 1 and first.pairs.tolist()[0] in full.pairs.tolist()


def test_world_views_filters_user_data_and_find(context, bunny):
    v, t = bunny
    world = abcd.World(context)
    mine = v.astype(np.float64)  # read in place: the world keeps it referenced
    a = world.add_view(mine, t)
    b = world.add(v, t, pose_b())
    assert world.collide().find(b, a).a == a
    # Deformation in place, no call: the next frame reads the new values.
    mine += 100.0
    frame = world.collide()
    assert frame.collisions == [] and frame.find(a, b) is None
    mine -= 100.0
    del mine  # the world still holds the array
    assert len(world.collide().collisions) == 1
    assert world.mesh(a)[0].dtype == np.float64

    # Groups and masks keep a and b apart; a pair filter does too.
    world.set_filter(a, group=1, mask=1)
    world.set_filter(b, group=2, mask=~0 & 0xFFFFFFFF)
    assert world.filter(a) == (1, 1)
    frame = world.collide()
    assert frame.collisions == [] and frame.filtered_pairs == 1
    world.set_filter(a)
    asked = []
    world.set_pair_filter(lambda i, j: asked.append((i, j)) or False)
    assert world.collide().collisions == [] and asked == [(a, b)]
    world.set_pair_filter(lambda i, j: True)
    assert len(world.collide().collisions) == 1

    def broken(i, j):
        raise KeyError("from the filter")
    world.set_pair_filter(broken)
    with pytest.raises(KeyError, match="from the filter"):
        world.collide()
    world.set_pair_filter(None)
    assert len(world.collide().collisions) == 1

    world.set_user_data(b, {"name": "bunny b"})
    assert world.user_data(b) == {"name": "bunny b"} and world.user_data(a) is None
    world.remove(b)
    with pytest.raises(abcd.Error):
        world.user_data(b)


def test_a_world_cannot_change_while_it_collides(context, bunny):
    v, t = bunny
    world = abcd.World(context)
    a = world.add(v, t)
    b = world.add(v, t, pose_b())
    seen = []

    def filter_that_removes(x, y):
        try:
            world.remove(b)
        except abcd.Error as e:
            seen.append(str(e))
        return True

    world.set_pair_filter(filter_that_removes)
    frame = world.collide(mode="conservative", resolution=256)
    assert len(seen) == 1 and "while World.collide() runs" in seen[0], seen
    assert len(frame.collisions) == 1 and len(world) == 2

    # From another thread while collide() runs with the GIL released: refused, never a crash.
    world.set_pair_filter(None)
    errors, done = [], threading.Event()

    def mutate():
        while not done.is_set():
            try:
                world.set_pose(a, np.eye(4))
            except abcd.Error as e:
                errors.append(str(e))
                return

    thread = threading.Thread(target=mutate)
    thread.start()
    try:
        for _ in range(20):
            world.collide(mode="conservative", resolution=256)
            if errors:
                break
    finally:
        done.set()
        thread.join()
    assert errors and "while World.collide() runs" in errors[0], errors


@pytest.mark.parametrize("layout", ["int64 triangles", "Fortran vertices", "big-endian vertices", "list vertices"])
def test_add_view_refuses_arrays_it_would_copy(context, bunny, layout):
    v, t = bunny
    world = abcd.World(context)
    vertices, triangles = v.astype(np.float64), t
    if layout == "int64 triangles":
        triangles = t.astype(np.int64)
    elif layout == "Fortran vertices":
        vertices = np.asfortranarray(vertices)
    elif layout == "big-endian vertices":
        vertices = vertices.astype(">f8")
    else:
        vertices = vertices.tolist()
    with pytest.raises(abcd.InputError, match="reads the array in place"):
        world.add_view(vertices, triangles)
    assert len(world) == 0
    world.add(vertices, triangles)  # add copies any layout
    assert len(world) == 1


def test_collide_object_is_the_frame_for_one_object(context, bunny):
    v, t = bunny
    world = abcd.World(context)
    a = world.add(v, t)
    b = world.add(v, t, pose_b())
    far = np.eye(4)
    far[0, 3] = 50.0
    c = world.add(v, t, far)
    whole = world.collide()
    assert [(r.a, r.b) for r in whole.collisions] == [(a, b)]
    mine = world.collide_object(b)
    assert [(r.a, r.b) for r in mine.collisions] == [(a, b)]
    assert mine.collisions[0].result.pairs.tolist() == whole.collisions[0].result.pairs.tolist()
    assert world.collide_object(c).collisions == []
    with pytest.raises(abcd.Error):
        world.collide_object(99)
