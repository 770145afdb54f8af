import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))


@pytest.fixture(autouse=True)
def fresh_scene():
    import bpy

    bpy.ops.wm.read_homefile(use_empty=True)
    yield
