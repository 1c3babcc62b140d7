"""A typed use of the package for mypy --strict (python/CMakeLists.txt runs it
there and then runs it): every type below comes from abcd's annotations and
its generated _abcd.pyi, so a signature that loses its types fails the check."""
import os
from typing import Optional

import numpy as np
import numpy.typing as npt

import abcd

DATA = os.environ.get("ABCD_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))


def pose(x: float) -> npt.NDArray[np.float64]:
    p = np.eye(4)
    p[0, 3] = x
    return p


def main() -> None:
    context = abcd.Context()
    detector = abcd.Detector(context)
    bunny: abcd.Mesh = abcd.load_mesh(os.path.join(DATA, "bunny.obj"))
    r: abcd.Result = detector.collide(bunny, bunny, pose_b=pose(0.3), mode="conservative")
    pairs: npt.NDArray[np.uint32] = r.pairs
    segments: npt.NDArray[np.float64] = r.segments
    v, t = bunny.positions, bunny.triangles
    same = detector.collide(v, t, None, v, t, pose(0.3), mode="conservative")
    assert pairs.tolist() == same.pairs.tolist() and segments.shape == (len(pairs), 2, 3)

    world = abcd.World(context)
    a = world.add(bunny)
    b = world.add(v, t, pose(0.3))
    world.set_filter(b, group=2, mask=~0)
    seen: list[tuple[int, int]] = []

    def on_contact(i: int, j: int, result: abcd.Result) -> Optional[bool]:
        seen.append((i, j))
        return len(result) == 0

    frame: abcd.Frame = world.collide(callback=on_contact)
    hit: Optional[abcd.ObjectResult] = frame.find(a, b)
    assert frame.stopped and hit is not None and seen == [(a, b)]
    picture: npt.NDArray[np.uint8] = detector.draw(r, bunny, bunny, pose_b=pose(0.3), width=64, height=48)
    whole: npt.NDArray[np.uint8] = world.draw(world.collide_sets([a], [b]), width=64, height=48)
    assert picture.shape == whole.shape == (48, 64, 4)
    volume: abcd.VolumeResult = detector.intersection_volume(bunny, bunny, pose_b=pose(0.3),
                                                             options=abcd.VolumeOptions(resolution=32))
    bracket: tuple[float, float, float] = (volume.lower, volume.volume, volume.upper)
    gradient: npt.NDArray[np.float64] = volume.gradient_b
    force: npt.NDArray[np.float64] = volume.wrench_b.force
    roi: Optional[npt.NDArray[np.float64]] = volume.roi
    assert bracket[0] <= bracket[1] <= bracket[2] and gradient.shape == (len(v), 3) and force.shape == (3,)
    assert roi is not None and roi.shape == (2, 3)
    print(len(pairs), "pairs;", len(frame.collisions), "object pair, stopped:", frame.stopped, "; volume",
          volume.volume)


if __name__ == "__main__":
    main()
