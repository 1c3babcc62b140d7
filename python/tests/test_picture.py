"""Pictures drawn by the library from Python (Detector.draw, draw_self,
World.draw, write_png) and World.collide_sets. Run by ctest with the package
from PYTHONPATH, as test_abcd.py."""
import os
import struct
import tempfile

import numpy as np
import pytest

import abcd

# abcd::palette (lib/include/abcd/picture.hpp): A's highlight red, B's green.
HIGHLIGHT_A = np.array([0.90, 0.12, 0.10])
HIGHLIGHT_B = np.array([0.10, 0.70, 0.20])
BASE_A = np.array([0.55, 0.62, 0.74])


@pytest.fixture(scope="module")
def pose_b():
    c, s = np.cos(np.radians(40)), np.sin(np.radians(40))
    return np.array([[c, 0, s, 0.4], [0, 1, 0, 0.05], [-s, 0, c, 0.1], [0, 0, 0, 1]])


def moved(x):
    p = np.eye(4)
    p[0, 3] = x
    return p


def pixels_of(image, colour):
    """Pixels of `colour` as shading leaves it: the colour scaled by 0.35..1."""
    rgb = image[..., :3].astype(float)
    k = rgb.max(axis=2) / (colour.max() * 255.0)
    expected = k[..., None] * colour * 255.0
    close = np.all(np.abs(rgb - expected) <= 5.0, axis=2) & (k >= 0.32) & (k <= 1.02)
    return int(close.sum())


def test_detector_draw_gives_an_rgba_image_of_the_query(detector, bunny, pose_b):
    r = detector.collide(bunny, bunny, pose_b=pose_b)
    assert len(r) > 100
    image = detector.draw(r, bunny, bunny, pose_b=pose_b, width=320, height=240)
    assert image.shape == (240, 320, 4) and image.dtype == np.uint8
    assert (image[..., 3] == 255).all()
    assert pixels_of(image, HIGHLIGHT_A) > 50
    assert pixels_of(image, HIGHLIGHT_B) > 50
    assert pixels_of(image, BASE_A) > 200
    # The same arguments as arrays, the pose positionally: the same picture.
    v, t = bunny
    again = detector.draw(r, v, t, None, v, t, pose_b, width=320, height=240)
    assert np.array_equal(again, image)
    # An empty result highlights nothing.
    empty = detector.collide(bunny, bunny, pose_b=moved(10.0))
    assert len(empty) == 0
    plain = detector.draw(empty, bunny, bunny, pose_b=pose_b, width=320, height=240)
    assert pixels_of(plain, HIGHLIGHT_A) == 0 and pixels_of(plain, HIGHLIGHT_B) == 0


def test_draw_options_and_errors_name_what_is_wrong(detector, bunny, pose_b):
    r = detector.collide(bunny, bunny, pose_b=pose_b)
    side = detector.draw(r, bunny, bunny, pose_b=pose_b, azimuth=90.0, elevation=0.0, width=64, height=32)
    assert side.shape == (32, 64, 4)
    with pytest.raises(abcd.InputError, match="width=8"):
        detector.draw(r, bunny, bunny, pose_b=pose_b, width=8)
    with pytest.raises(abcd.InputError, match="set both"):
        detector.draw(r, bunny, bunny, pose_b=pose_b, azimuth=10.0)
    with pytest.raises(abcd.InputError, match=r"draw\(\): argument 'pose_b' must have shape \(4, 4\)"):
        detector.draw(r, bunny, bunny, pose_b=np.eye(3))
    tiny = detector.collide(np.eye(3), [[0, 1, 2]], np.eye(3), [[0, 1, 2]])
    with pytest.raises(abcd.InputError, match="names a triangle"):
        detector.draw(r, np.eye(3), [[0, 1, 2]], np.eye(3), [[0, 1, 2]])
    assert detector.draw(tiny, np.eye(3), [[0, 1, 2]], np.eye(3), [[0, 1, 2]], width=16, height=16).shape == (16, 16, 4)


def test_draw_self_highlights_in_a_colour(detector, bunny):
    r = detector.collide_self(bunny)
    image = detector.draw_self(r, bunny, width=160, height=120)
    assert image.shape == (120, 160, 4)
    assert pixels_of(image, BASE_A) > 100
    assert pixels_of(image, HIGHLIGHT_B) == 0


def test_write_png_writes_the_image_and_refuses_other_arrays(detector, bunny, pose_b):
    r = detector.collide(bunny, bunny, pose_b=pose_b)
    image = detector.draw(r, bunny, bunny, pose_b=pose_b, width=96, height=72)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "bunny.png")
        abcd.write_png(image, path)
        with open(path, "rb") as f:
            head = f.read(24)
        assert head[:8] == b"\x89PNG\r\n\x1a\n"
        assert struct.unpack(">II", head[16:24]) == (96, 72)  # IHDR: width, height
        with pytest.raises(TypeError, match="image"):
            abcd.write_png(image[..., :3], path)
        with pytest.raises(abcd.InputError, match="cannot write picture"):
            abcd.write_png(image, os.path.join(folder, "no", "such", "dir.png"))


def test_world_draw_and_collide_sets(context, bunny, pose_b):
    world = abcd.World(context)
    a = world.add(bunny)
    b = world.add(bunny, pose_b)
    c = world.add(bunny, moved(10.0))
    frame = world.collide()
    assert [(o.a, o.b) for o in frame.collisions] == [(a, b)]
    image = world.draw(frame, width=200, height=150)
    assert image.shape == (150, 200, 4)
    assert pixels_of(image, HIGHLIGHT_A) + pixels_of(image, HIGHLIGHT_B) > 20
    sets = world.collide_sets([a], [b, c])
    assert [(o.a, o.b) for o in sets.collisions] == [(a, b)]
    assert sets.collisions[0].result.pairs.tolist() == frame.collisions[0].result.pairs.tolist()
    assert world.collide_sets([c], [a, b]).collisions == []
    assert world.collide_sets([], [a, b, c]).collisions == []
    seen = []
    world.collide_sets((a, b), (a, b), callback=lambda x, y, r: seen.append((x, y)))
    assert seen == [(a, b)]
    with pytest.raises(abcd.InputError):
        world.collide_sets([99], [a])
