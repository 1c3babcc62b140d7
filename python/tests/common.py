"""What several Python tests name alike: the bundled data (ABCD_DATA_DIR),
collide (ABCD_COLLIDE_EXE, python/CMakeLists.txt sets both; the tests that
need it are skipped without it) and the bunny pair's pose. Imported by
file name: pytest puts this directory on sys.path."""
import os

import numpy as np
import pytest

DATA = os.environ.get("ABCD_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))
BUNNY = os.path.join(DATA, "bunny.obj")
COLLIDE = os.environ.get("ABCD_COLLIDE_EXE")
needs_collide = pytest.mark.skipif(not COLLIDE, reason="ABCD_COLLIDE_EXE not set (collide not built)")


def pose_b():
    """collide's --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1: T * R, row-major."""
    c, s = np.cos(np.radians(40.0)), np.sin(np.radians(40.0))
    return np.array([[c, 0, s, 0.4], [0, 1, 0, 0.05], [-s, 0, c, 0.1], [0, 0, 0, 1.0]])
