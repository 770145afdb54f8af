"""Bad selections and bad meshes give a reported error (RuntimeError in scripts), never a crash."""
import bpy
import numpy as np
import pytest

from conftest import add_shape, select


def _error():
    return bpy.context.scene.symcorr.last_error


def test_one_object_selected(addon):
    a = add_shape("quadruped", "A")
    select([a], a)
    with pytest.raises(RuntimeError, match="exactly two"):
        bpy.ops.symcorr.match_selected()
    assert "exactly two" in _error()


def test_three_objects_selected(addon):
    objs = [add_shape("quadruped", n) for n in "ABC"]
    select(objs, objs[0])
    with pytest.raises(RuntimeError, match="exactly two"):
        bpy.ops.symcorr.match_selected()


def test_non_mesh_object(addon):
    a = add_shape("quadruped", "A")
    empty = bpy.data.objects.new("Empty", None)
    bpy.context.scene.collection.objects.link(empty)
    select([a, empty], empty)
    with pytest.raises(RuntimeError, match="not a mesh"):
        bpy.ops.symcorr.match_selected()
    select([empty], empty)
    with pytest.raises(RuntimeError, match="not a mesh"):
        bpy.ops.symcorr.extract_skeleton()


def test_empty_mesh(addon):
    from symcorr_blender import mesh_data

    a = add_shape("quadruped", "A")
    e = mesh_data.new_mesh_object("Nothing", np.zeros((0, 3)))
    select([a, e], e)
    with pytest.raises(RuntimeError, match="empty"):
        bpy.ops.symcorr.match_selected()
    select([e], e)
    with pytest.raises(RuntimeError, match="empty"):
        bpy.ops.symcorr.extract_skeleton()


def test_mesh_without_faces(addon):
    from symcorr_blender import mesh_data

    w = mesh_data.new_mesh_object("Wire", np.eye(3), edges=[[0, 1], [1, 2]])
    select([w], w)
    with pytest.raises(RuntimeError, match="no faces"):
        bpy.ops.symcorr.extract_skeleton()


def test_mesh_with_nan(addon):
    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    b.data.vertices[5].co = (float("nan"), 0.0, 0.0)
    select([a, b], b)
    with pytest.raises(RuntimeError, match="NaN"):
        bpy.ops.symcorr.match_selected()
    select([b], b)
    with pytest.raises(RuntimeError, match="NaN"):
        bpy.ops.symcorr.extract_skeleton()
    assert "B.skeleton" not in bpy.data.objects


def test_degenerate_mesh_is_an_engine_error_not_a_crash(addon):
    from symcorr_blender import mesh_data

    flat = mesh_data.new_mesh_object("Flat", np.zeros((3, 3)), [[0, 1, 2]])
    select([flat], flat)
    with pytest.raises(RuntimeError):
        bpy.ops.symcorr.extract_skeleton()
    assert _error()


def test_draw_links_without_a_result(addon):
    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    select([a, b], b)
    with pytest.raises(RuntimeError, match="no stored match"):
        bpy.ops.symcorr.draw_links()


def test_inspect_needs_a_links_object(addon):
    a = add_shape("quadruped", "A")
    select([a], a)
    with pytest.raises(RuntimeError, match="links object"):
        bpy.ops.symcorr.inspect_link(index=0)


def test_skeleton_edited_into_nothing(addon):
    import bmesh

    a = add_shape("quadruped", "A")
    select([a], a)
    bpy.ops.symcorr.extract_skeleton()
    sk = bpy.data.objects["A.skeleton"]
    bm = bmesh.new()
    bm.from_mesh(sk.data)
    bmesh.ops.delete(bm, geom=list(bm.edges), context='EDGES_FACES')
    bm.to_mesh(sk.data)
    bm.free()
    select([a], a)
    with pytest.raises(RuntimeError, match="no edges|no vertices"):
        bpy.ops.symcorr.update_skeleton()
    assert "A.skeleton" in bpy.data.objects  # the artist's object is left alone
