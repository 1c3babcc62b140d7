"""What the Python tests share: the bundled data and one context a test
module, as a program would have (the EGL context is current on pytest's main
thread), with a detector on it and the bundled bunny."""
import os

import pytest

import abcd

from common import DATA


@pytest.fixture(scope="module")
def context():
    return abcd.Context()


@pytest.fixture(scope="module")
def detector(context):
    return abcd.Detector(context)


@pytest.fixture(scope="module")
def bunny():
    return abcd.load_mesh(os.path.join(DATA, "bunny.obj"))
