"""Rig transfer: a rigged generated human onto a differently tessellated, moved copy.

The human has feet pointing forward ("humanoid_feet"): the plain generated humanoid is front/back
symmetric, so a 180° turn about its vertical axis maps it onto itself with left and right
exchanged; no cue can then tell which arm is the left one, and "arm.L lands on the left arm" would
only test a tie-break."""
import math

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from conftest import add_shape, select

C, S = math.cos(math.radians(35)), math.sin(math.radians(35))
BONES = {  # name: (head, tail, parent) in the humanoid's local coordinates (see make_humanoid)
    "spine": ((0, 0, 0.95), (0, 0, 1.45), None),
    "head": ((0, 0, 1.5), (0, 0, 1.78), "spine"),
    "arm.L": ((0.2, 0, 1.45), (0.2 + 0.62 * C, 0, 1.45 - 0.62 * S), "spine"),
    "arm.R": ((-0.2, 0, 1.45), (-0.2 - 0.62 * C, 0, 1.45 - 0.62 * S), "spine"),
    "leg.L": ((0.09, 0, 0.92), (0.2, 0, 0.06), "spine"),
    "leg.R": ((-0.09, 0, 0.92), (-0.2, 0, 0.06), "spine"),
}


def _segment_distance(P, a, b):
    a, b = np.array(a), np.array(b)
    t = np.clip(((P - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
    return np.linalg.norm(P - (a + t[:, None] * (b - a)), axis=1)


def rig_humanoid(obj):
    """Armature with the bones above, rigid skin weights (nearest bone), an action on arm.L."""
    arm = bpy.data.objects.new("Armature", bpy.data.armatures.new("Armature"))
    bpy.context.scene.collection.objects.link(arm)
    arm.matrix_world = obj.matrix_world.copy()
    select([arm], arm)
    bpy.ops.object.mode_set(mode='EDIT')
    for name, (h, t, parent) in BONES.items():
        eb = arm.data.edit_bones.new(name)
        eb.head, eb.tail = h, t
        if parent:
            eb.parent = arm.data.edit_bones[parent]
    bpy.ops.object.mode_set(mode='OBJECT')
    P = np.array([v.co[:] for v in obj.data.vertices])
    D = np.stack([_segment_distance(P, h, t) for h, t, _ in BONES.values()], axis=1)
    nearest = D.argmin(axis=1)
    for k, name in enumerate(BONES):
        g = obj.vertex_groups.new(name=name)
        g.add([int(i) for i in np.flatnonzero(nearest == k)], 1.0, 'REPLACE')
    mod = obj.modifiers.new("Armature", 'ARMATURE')
    mod.object = arm
    pb = arm.pose.bones["arm.L"]
    pb.rotation_mode = 'QUATERNION'
    pb.keyframe_insert("rotation_quaternion", frame=1)
    pb.rotation_quaternion = Quaternion((1, 0, 0), 0.8)  # about the bone-local x axis (y is along the bone)
    pb.keyframe_insert("rotation_quaternion", frame=10)
    pb.rotation_quaternion = (1, 0, 0, 0)
    return arm


def _matched_pair():
    src = add_shape("humanoid_feet", "Src", voxel=0.03)
    tgt = add_shape("humanoid_feet", "Tgt", voxel=0.035)  # another tessellation of the same body
    tgt.location = (3.0, 1.0, 0.0)
    tgt.rotation_euler = (0.0, 0.0, 0.7)
    tgt.scale = (1.2, 1.2, 1.2)
    bpy.context.view_layer.update()
    arm = rig_humanoid(src)
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.match_selected() == {"FINISHED"}
    return src, tgt, arm


def test_transfer_rig_places_bones_and_binds_the_target(addon):
    src, tgt, arm = _matched_pair()
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    rig = bpy.data.objects["Tgt.rig"]
    assert sorted(b.name for b in rig.data.bones) == sorted(BONES)
    assert rig.data.bones["head"].parent.name == "spine"
    assert np.allclose(np.array(rig.matrix_world), np.array(tgt.matrix_world), atol=1e-6)
    for name, (h, t, _) in BONES.items():
        b = rig.data.bones[name]
        assert np.linalg.norm(np.array(b.head_local) - h) < 0.06, name  # body 1.8 tall
        assert np.linalg.norm(np.array(b.tail_local) - t) < 0.06, name
    assert rig.data.bones["leg.L"].head_local.x > 0 and rig.data.bones["arm.R"].tail_local.x < 0  # no flip
    mod = next(m for m in tgt.modifiers if m.type == 'ARMATURE')
    assert mod.object is rig
    assert sorted(g.name for g in tgt.vertex_groups) == sorted(BONES)
    assert rig.animation_data.action is arm.animation_data.action
    assert "6 bones, 6 vertex groups" in bpy.context.scene.symcorr.last_message

    # the new rig deforms the target: bending arm.L moves the left hand, not the right one
    W = np.array([v.co[:] for v in tgt.data.vertices])
    left_hand = np.flatnonzero((W[:, 0] > 0.55) & (W[:, 2] < 1.2))
    right_hand = np.flatnonzero((W[:, 0] < -0.55) & (W[:, 2] < 1.2))
    assert len(left_hand) > 10 and len(right_hand) > 10
    rig.animation_data.action = None
    pb = rig.pose.bones["arm.L"]
    pb.rotation_mode = 'QUATERNION'
    pb.rotation_quaternion = Quaternion((1, 0, 0), 0.8)  # about the bone-local x axis (y is along the bone)
    bpy.context.view_layer.update()
    dg = bpy.context.evaluated_depsgraph_get()
    ev = tgt.evaluated_get(dg).to_mesh()
    E = np.array([v.co[:] for v in ev.vertices])
    tgt.evaluated_get(dg).to_mesh_clear()
    assert np.linalg.norm(E[left_hand] - W[left_hand], axis=1).mean() > 0.1
    assert np.linalg.norm(E[right_hand] - W[right_hand], axis=1).max() < 1e-4


def test_bones_follow_the_branches_to_the_ends_of_longer_legs(addon):
    # The target's legs are 1.4 times as long (everything below the hips stretched downwards):
    # the leg bones must end at its feet, not where the source's feet were.
    src = add_shape("humanoid_feet", "Src", voxel=0.03)
    tgt = add_shape("humanoid_feet", "Tgt", voxel=0.03)
    co = np.array([v.co[:] for v in tgt.data.vertices])
    low = co[:, 2] < 0.92
    co[low, 2] = 0.92 - (0.92 - co[low, 2]) * 1.4
    tgt.data.vertices.foreach_set("co", co.ravel())
    tgt.data.update()
    arm = rig_humanoid(src)
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.match_selected() == {"FINISHED"}
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    rig = bpy.data.objects["Tgt.rig"]
    height = co[:, 2].max() - co[:, 2].min()
    for name in ("leg.L", "leg.R"):
        h, t, _ = BONES[name]
        want_tail = np.array([t[0], t[1], 0.92 - (0.92 - t[2]) * 1.4])
        got = np.array(rig.data.bones[name].tail_local)
        assert np.linalg.norm(got - want_tail) < 0.05 * height, (name, got, want_tail)
        assert np.linalg.norm(np.array(rig.data.bones[name].head_local) - h) < 0.05 * height, name
    for name in ("arm.L", "arm.R", "head"):  # above the hips nothing moved
        h, t, _ = BONES[name]
        assert np.linalg.norm(np.array(rig.data.bones[name].tail_local) - t) < 0.05 * height, name


def test_transfer_rig_replaces_its_previous_result(addon):
    src, tgt, arm = _matched_pair()
    select([src, tgt], tgt)
    bpy.ops.symcorr.transfer_rig()
    bpy.ops.symcorr.transfer_rig(motion=False)
    rigs = [o for o in bpy.data.objects if o.get("symcorr_role") == "rig"]
    assert len(rigs) == 1
    assert len([m for m in tgt.modifiers if m.type == 'ARMATURE']) == 1


def test_transfer_rig_needs_an_armature(addon):
    a = add_shape("humanoid", "A", voxel=0.035)
    b = add_shape("humanoid", "B", voxel=0.035)
    select([a, b], b)
    bpy.ops.symcorr.match_selected()
    with pytest.raises(RuntimeError, match="no armature"):
        bpy.ops.symcorr.transfer_rig()


def test_transfer_rig_scales_root_motion_to_the_target(addon):
    """A walk's root translation on a body 1.5 times as large moves 1.5 times as far; rotations
    and the source's own action stay as they were."""
    from mathutils import Matrix

    src = add_shape("humanoid_feet", "Src", voxel=0.03)
    tgt = add_shape("humanoid_feet", "Big", voxel=0.035)
    tgt.data.transform(Matrix.Scale(1.5, 4))  # the geometry is larger, not the object's scale
    tgt.location = (4.0, 0.0, 0.0)
    bpy.context.view_layer.update()
    arm = rig_humanoid(src)
    spine = arm.pose.bones["spine"]
    spine.location = (0.0, 0.0, 0.0)
    spine.keyframe_insert("location", frame=1)
    spine.location = (0.0, 0.4, 0.1)  # bone-local: 0.4 along the spine, 0.1 forward
    spine.keyframe_insert("location", frame=20)
    spine.location = (0.0, 0.0, 0.0)
    action = arm.animation_data.action
    before = {(fc.data_path, fc.array_index): [tuple(k.co) for k in fc.keyframe_points] for fc in action.fcurves}
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.match_selected() == {"FINISHED"}
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    rig = bpy.data.objects["Big.rig"]
    moved = rig.animation_data.action
    assert moved is not action and moved.name == f"{action.name}.Big"
    after = {(fc.data_path, fc.array_index): [tuple(k.co) for k in fc.keyframe_points] for fc in action.fcurves}
    assert after == before  # the source's action is untouched
    ratio = sum(b.length for b in rig.data.bones) / sum(b.length for b in arm.data.bones)
    assert 1.35 < ratio < 1.65
    for fc in moved.fcurves:
        keys = [k.co[1] for k in fc.keyframe_points]
        orig = [v for _, v in before[(fc.data_path, fc.array_index)]]
        if fc.data_path == 'pose.bones["spine"].location':
            assert np.allclose(keys, np.array(orig) * ratio, atol=1e-6)
        else:  # the arm's rotation keys
            assert np.allclose(keys, orig, atol=1e-6)
    assert any(fc.data_path == 'pose.bones["spine"].location' and fc.array_index == 1 and
               abs(fc.evaluate(20) - 0.4 * ratio) < 1e-3 for fc in moved.fcurves)
    # running it again replaces the copy instead of piling up actions
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    assert len([a for a in bpy.data.actions if a.name.startswith(f"{action.name}.Big")]) == 1
    # ... unless the artist uses that copy elsewhere: it is kept, and the new one gets another name
    keeper = bpy.data.objects.new("Keeper", None)
    bpy.context.scene.collection.objects.link(keeper)
    keeper.animation_data_create()
    keeper.animation_data.action = bpy.data.objects["Big.rig"].animation_data.action
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    copies = [a for a in bpy.data.actions if a.name.startswith(f"{action.name}.Big")]
    assert len(copies) == 2 and keeper.animation_data.action in copies
    assert bpy.data.objects["Big.rig"].animation_data.action is not keeper.animation_data.action


def _scene_state():
    """Everything a failed operator might leave behind, comparable with ==."""
    state = {k: sorted(getattr(bpy.data, k).keys()) for k in ("objects", "meshes", "armatures", "actions",
                                                                  "materials", "collections")}
    for o in bpy.data.objects:
        if o.type == 'MESH':
            co = np.empty(len(o.data.vertices) * 3)
            o.data.vertices.foreach_get("co", co)
            state[o.name] = (sorted(g.name for g in o.vertex_groups), sorted(a.name for a in o.data.attributes),
                             sorted(m.name for m in o.modifiers), o.parent.name if o.parent else None,
                             float(co.sum()))
    return state


def test_a_transfer_that_fails_midway_leaves_the_scene_as_it_was(addon, monkeypatch):
    from symcorr_blender import transfer

    src, tgt, arm = _matched_pair()
    before = _scene_state()

    def fail(*args, **kwargs):
        raise RuntimeError("failure injected after the vertex groups were written")

    monkeypatch.setattr(transfer, "transfer_attributes", fail)
    select([src, tgt], tgt)
    with pytest.raises(RuntimeError, match="failure injected"):
        bpy.ops.symcorr.transfer()
    assert _scene_state() == before
    # The rig transfer fails after creating the rig and while writing the weights: nothing stays.
    real = transfer.transfer_vertex_groups

    def fail_after_writing(source, target, vmap):
        real(source, target, vmap)
        raise RuntimeError("failure injected in the rig transfer")

    monkeypatch.setattr(transfer, "transfer_vertex_groups", fail_after_writing)
    with pytest.raises(RuntimeError, match="failure injected in the rig transfer"):
        bpy.ops.symcorr.transfer_rig()
    assert _scene_state() == before
    assert not [o for o in bpy.data.objects if o.get("symcorr_role") == "rig"]


def test_euler_keys_constraints_and_parenting_carry_over(addon):
    src, tgt, arm = _matched_pair()
    # The source rig is keyed in Euler angles and has a constraint aimed at its own bones.
    pb = arm.pose.bones["arm.L"]
    pb.rotation_mode = 'XYZ'
    arm.animation_data_clear()
    pb.rotation_euler = (0.0, 0.0, 0.0)
    pb.keyframe_insert("rotation_euler", frame=1)
    pb.rotation_euler = (0.8, 0.0, 0.0)
    pb.keyframe_insert("rotation_euler", frame=10)
    c = arm.pose.bones["leg.L"].constraints.new('COPY_ROTATION')
    c.target, c.subtarget, c.influence = arm, "spine", 0.5
    select([src, tgt], tgt)
    assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
    rig = bpy.data.objects["Tgt.rig"]
    assert rig.pose.bones["arm.L"].rotation_mode == 'XYZ'
    scene = bpy.context.scene
    scene.frame_set(10)
    assert abs(rig.pose.bones["arm.L"].rotation_euler.x - 0.8) < 1e-4  # the Euler keys drive the new bone
    scene.frame_set(1)
    copied = rig.pose.bones["leg.L"].constraints
    assert len(copied) == 1 and copied[0].type == 'COPY_ROTATION'
    assert copied[0].target is rig and copied[0].subtarget == "spine" and abs(copied[0].influence - 0.5) < 1e-6
    # The target follows its rig.
    assert tgt.parent is rig
    before = tgt.matrix_world.translation.copy()
    rig.location.x += 1.0
    bpy.context.view_layer.update()
    assert abs((tgt.matrix_world.translation - before).x - 1.0) < 1e-6


def _posed_hand_motion(tgt, rig, hand):
    """Mean displacement of the ``hand`` vertices when arm.L turns about its local x axis."""
    rig.animation_data_clear()
    pb = rig.pose.bones["arm.L"]
    pb.rotation_mode = 'QUATERNION'
    W = np.array([v.co[:] for v in tgt.data.vertices])
    pb.rotation_quaternion = Quaternion((1, 0, 0), 0.8)
    bpy.context.view_layer.update()
    dg = bpy.context.evaluated_depsgraph_get()
    ev = tgt.evaluated_get(dg).to_mesh()
    E = np.array([v.co[:] for v in ev.vertices])
    tgt.evaluated_get(dg).to_mesh_clear()
    pb.rotation_quaternion = (1, 0, 0, 0)
    return (E[hand] - W[hand]).mean(axis=0)


def test_the_same_action_moves_a_turned_target_the_same_way(addon):
    # The target's mesh data is turned 90° about z (the object transform stays identity): the
    # transferred arm.L must swing the left hand the same way relative to the body.
    src = add_shape("humanoid_feet", "Src", voxel=0.03)
    plain = add_shape("humanoid_feet", "Plain", voxel=0.035)
    turned = add_shape("humanoid_feet", "Turned", voxel=0.035)
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    co = np.array([v.co[:] for v in turned.data.vertices]) @ Rz.T
    turned.data.vertices.foreach_set("co", co.ravel())
    turned.data.update()
    rig_humanoid(src)
    motions = {}
    for tgt in (plain, turned):
        select([src, tgt], tgt)
        assert bpy.ops.symcorr.match_selected() == {"FINISHED"}
        assert bpy.ops.symcorr.transfer_rig() == {"FINISHED"}
        W = np.array([v.co[:] for v in tgt.data.vertices])
        body = W @ Rz if tgt is turned else W  # back in the body's own frame
        hand = np.flatnonzero((body[:, 0] > 0.55) & (body[:, 2] < 1.2))
        assert len(hand) > 10
        m = _posed_hand_motion(tgt, bpy.data.objects[f"{tgt.name}.rig"], hand)
        motions[tgt.name] = m @ Rz if tgt is turned else m
    # The joints themselves land where the plain target's are, turned with the data.
    plain_rig, turned_rig = bpy.data.objects["Plain.rig"], bpy.data.objects["Turned.rig"]
    for bone in plain_rig.data.bones:
        other = turned_rig.data.bones[bone.name]
        for x, y in ((bone.head_local, other.head_local), (bone.tail_local, other.tail_local)):
            assert np.linalg.norm(Rz @ np.array(x) - np.array(y)) < 0.03 * 1.8, bone.name
    a, b = motions["Plain"], motions["Turned"]
    assert np.linalg.norm(a) > 0.1 and np.linalg.norm(b) > 0.1
    cos = a @ b / (np.linalg.norm(a) * np.linalg.norm(b))
    assert cos > math.cos(math.radians(15)), (a, b)
