"""symcorr imports inside Blender and works on Blender mesh data."""
import numpy as np


def test_import_symcorr_inside_blender():
    import bpy  # noqa: F401
    import symcorr

    assert hasattr(symcorr, "extract_skeleton")


def test_addon_finds_native_module(addon):
    module = addon.native.load()
    assert module.__name__ == "symcorr"
    assert addon.native.error_message() is None


def test_skeleton_of_a_blender_mesh():
    import bpy
    import symcorr

    bpy.ops.mesh.primitive_cylinder_add(vertices=32, depth=4.0, radius=0.3)
    bpy.ops.object.modifier_add(type="TRIANGULATE")
    obj = bpy.context.active_object
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).to_mesh()
    V = np.array([v.co[:] for v in mesh.vertices])
    F = np.array([p.vertices[:] for p in mesh.polygons])
    sk, info = symcorr.extract_skeleton(V, F)
    assert len(sk.vertex_node) == len(V)
    assert sk.kinds.count("end") == 2  # a cylinder's skeleton is a segment
    assert sk.n_loops == 0


def test_bad_input_raises_python_error_not_crash():
    import pytest
    import symcorr

    with pytest.raises(ValueError):
        symcorr.extract_skeleton(np.full((3, 3), np.nan), np.array([[0, 1, 2]]))
