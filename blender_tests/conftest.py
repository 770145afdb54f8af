import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))

_SHAPES = {}


@pytest.fixture(scope="session")
def addon():
    """The add-on, registered once for the session (from the source tree)."""
    import bpy
    import symcorr_blender

    if not hasattr(bpy.types.Scene, "symcorr"):
        symcorr_blender.register()
    yield symcorr_blender
    symcorr_blender.unregister()


@pytest.fixture(autouse=True)
def fresh_scene():
    import bpy

    bpy.ops.wm.read_homefile(use_empty=True)
    yield


def shape_arrays(name, voxel=0.03, limbs=0):
    """Generated shape (cached per session): (V, F)."""
    import symcorr

    key = (name, voxel, limbs)
    if key not in _SHAPES:
        _SHAPES[key] = symcorr.make_shape(name, voxel, limbs)
    return _SHAPES[key]


def add_shape(name, object_name=None, voxel=0.03, location=(0, 0, 0), limbs=0):
    """A generated shape as a new mesh object in the scene."""
    from symcorr_blender import mesh_data

    V, F = shape_arrays(name, voxel, limbs)
    obj = mesh_data.new_mesh_object(object_name or name, V, F)
    obj.location = location
    return obj


def select(objs, active):
    import bpy

    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active
