"""Transfer a rig (armature, skin weights, action) from the source mesh to the target through the match.

Bone joints lie inside the limbs, along the curve skeleton, so they are carried along it: a
joint whose nearest source skeleton node n lies on the skeleton path between two matched
feature nodes a and b (the shortest such path: the branch it is on) goes to the same relative
arc position t = d(a, n) / d(a, b) on the target's path between the matches of a and b, plus its
offset from n scaled by the ratio of the two skeletons' radii there and turned as the whole body
turns (the Kabsch rotation of the source vertices onto their images; ``branch_points``). A shin
that ends at the source's paw therefore ends at the target's hoof, however differently long the
two legs are. A joint on no matched branch (beyond the last matched feature) is carried by the
surface around it instead: its ``ring`` (the k nearest source vertices) is mapped to the target by
the dense surface map (``transfer.surface_maps``, source → target, nearest vertices); the target joint is the
mapped ring's centroid plus the joint's offset from its own ring centroid, scaled by the ratio of
the two rings' spreads (``map_points``). Each bone's roll turns with the body around it: its rest
z axis is carried by the rotation that best maps the bone's rings onto their images
(``local_rotation``, Kabsch), so that a bone-local rotation moves the target's limb the way it
moves the source's, however the target's mesh data is turned. The new armature ``<target>.rig`` is a copy of the source armature
(bone names, hierarchy, rolls, constraints) with moved joints, placed at the target's
transform; the target gets the source's vertex groups (interpolated over the surface map's
source triangles) and an Armature modifier; the source
rig's action, if any, goes to the new rig: bone-local rotations carry over as they are, and
bone translations (root motion) are scaled by the size ratio of the two rigs (``rig_scale``), in
a copy ``<action>.<target>`` when that ratio is not 1, so the source keeps its own action.
"""
import numpy as np

from . import mesh_data, skeleton_object, transfer

RING = 24


def source_armature(mesh_obj):
    """The armature deforming ``mesh_obj`` (first Armature modifier, else an armature parent), or None."""
    for mod in mesh_obj.modifiers:
        if mod.type == 'ARMATURE' and mod.object is not None:
            return mod.object
    if mesh_obj.parent is not None and mesh_obj.parent.type == 'ARMATURE':
        return mesh_obj.parent
    return None


def rings(points, VS):
    """The ``RING`` nearest source vertices of each point (one index array per point)."""
    out = []
    for p in np.asarray(points, dtype=float).reshape(-1, 3):
        d2 = ((VS - p) ** 2).sum(axis=1)
        out.append(np.argpartition(d2, min(RING, len(d2) - 1))[:RING])
    return out


def map_points(points, VS, VT, forward, point_rings=None):
    """Carry points in source-local coordinates to target-local ones (see the module comment);
    ``point_rings``: their ``rings`` when already known."""
    out = []
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    for p, ring in zip(points, point_rings if point_rings is not None else rings(points, VS)):
        cs = VS[ring].mean(axis=0)
        ct = VT[forward[ring]].mean(axis=0)
        rs = np.sqrt(((VS[ring] - cs) ** 2).sum(axis=1).mean())
        rt = np.sqrt(((VT[forward[ring]] - ct) ** 2).sum(axis=1).mean())
        scale = rt / rs if rs > 1e-12 else 1.0
        out.append(ct + (p - cs) * scale)
    return np.array(out).reshape(-1, 3)


def branch_points(sc, points, source_skeleton, target_skeleton, node_pairs, rotation=None):
    """Carry points along matched skeleton branches (see the module comment).

    ``source_skeleton`` / ``target_skeleton``: native skeletons in the meshes' local coordinates;
    ``node_pairs``: matched (source node, target node); ``rotation`` (3×3, optional): how the body
    turns from source to target, applied to each point's offset from its skeleton node. Returns
    (#P×3 points, #P bool: carried along a branch); points that are not get NaN rows.
    """
    PS, RS = np.asarray(source_skeleton.positions), np.asarray(source_skeleton.radius)
    PT, RT = np.asarray(target_skeleton.positions), np.asarray(target_skeleton.radius)
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    out = np.full((len(points), 3), np.nan)
    ok = np.zeros(len(points), dtype=bool)
    pairs = sorted({(int(a), int(b)) for a, b in node_pairs})
    if len(pairs) < 2 or not len(PS) or not len(PT):
        return out, ok
    D = np.asarray(sc.skeleton_distances(source_skeleton))
    finite = D[np.isfinite(D)]
    tol = 1e-9 * (finite.max() if len(finite) else 1.0)
    src = np.array([a for a, _ in pairs])
    length = D[np.ix_(src, src)]
    usable = np.triu(np.isfinite(length) & (length > 0), 1)
    for k, p in enumerate(points):
        n = int(np.argmin(((PS - p) ** 2).sum(axis=1)))
        # The shortest path between two matched nodes that passes through n: the branch n is on.
        through = D[src, n][:, None] + D[src, n][None, :] - length <= tol
        candidates = np.argwhere(through & usable)
        if not len(candidates):
            continue
        i, j = min(candidates.tolist(), key=lambda c: (length[c[0], c[1]], c[0], c[1]))
        t = D[src[i], n] / length[i, j]
        path = list(sc.skeleton_shortest_path(target_skeleton, pairs[i][1], pairs[j][1]))
        if len(path) < 1:
            continue
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(PT[path], axis=0), axis=1))])
        m = min(int(np.searchsorted(arc, t * arc[-1])), len(path) - 1)
        if m > 0 and arc[m] > arc[m - 1]:  # interpolate between the two nodes around t
            s = (t * arc[-1] - arc[m - 1]) / (arc[m] - arc[m - 1])
            base = (1 - s) * PT[path[m - 1]] + s * PT[path[m]]
            radius = (1 - s) * RT[path[m - 1]] + s * RT[path[m]]
        else:
            base, radius = PT[path[m]], RT[path[m]]
        scale = radius / RS[n] if RS[n] > 1e-12 else 1.0
        offset = (p - PS[n]) * scale
        out[k] = base + (rotation @ offset if rotation is not None else offset)
        ok[k] = True
    return out, ok


def _skeleton_of(sc, mesh_obj, V, F):
    return skeleton_object.read_skeleton_object(mesh_obj, sc, V, F)[0]


def _matched_nodes(result, PS, PT):
    """Matched (source node, target node) of ``result``; empty when a skeleton was edited since the
    match (a feature's node is then not where the result says it is)."""
    pairs = []
    for m in result.get("matches", []):
        fs, ft = result["source"]["feature_nodes"][m["source"]], result["target"]["feature_nodes"][m["target"]]
        a, b = fs.get("skeleton_node", -1), ft.get("skeleton_node", -1)
        if not (0 <= a < len(PS) and 0 <= b < len(PT)):
            return []
        if not (np.allclose(PS[a], fs["position"], atol=1e-5) and np.allclose(PT[b], ft["position"], atol=1e-5)):
            return []
        pairs.append((a, b))
    return pairs


def kabsch_rotation(X, Y):
    """Proper rotation R minimising Σ |R (x − x̄) − (y − ȳ)|²; None when X is too flat or too thin
    to fix one (smallest singular value below 1e-3 of the largest)."""
    X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
    H = (X - X.mean(axis=0)).T @ (Y - Y.mean(axis=0))
    U, S, Vt = np.linalg.svd(H)
    if S[0] <= 0 or S[2] < 1e-3 * S[0]:
        return None
    d = np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0
    return Vt.T @ np.diag([1.0, 1.0, d]) @ U.T


def local_rotation(point_rings, VS, VT, forward):
    """How the body turns around some points on its way to the target: the Kabsch rotation of
    their ``rings`` onto the rings' images under ``forward``; None when it is not defined."""
    ring = np.unique(np.concatenate(point_rings))
    if len(ring) < 4:
        return None
    return kabsch_rotation(VS[ring], VT[forward[ring]])


def source_bone_z_axes(bones, to_source):
    """Each bone's rest z axis (its roll) in the source mesh's local coordinates."""
    M = np.array(to_source.to_3x3())
    out = []
    for b in bones:
        z = M @ np.array(b.z_axis)
        out.append(z / (np.linalg.norm(z) or 1.0))
    return out


def rig_scale(source_bones, target_bones):
    """Size ratio of two rigs with the same bones: summed bone lengths, target over source (1 if empty)."""
    ls = sum(b.length for b in source_bones)
    lt = sum(b.length for b in target_bones)
    return lt / ls if ls > 1e-12 and lt > 1e-12 else 1.0


def scaled_action(action, factor, name):
    """``action`` with every bone translation key (``pose.bones[...].location``) times ``factor``.

    Returns ``action`` itself when it has no translation keys or ``factor`` is 1 (within 1e-3);
    otherwise a copy named ``name``. An earlier copy of that name is replaced when nothing uses it
    any more (the rig it belonged to is replaced first); one still in use is kept, and Blender
    gives the new copy a numbered name."""
    import bpy

    def is_translation(fc):
        return fc.data_path.startswith("pose.bones[") and fc.data_path.endswith("].location")

    if abs(factor - 1.0) <= 1e-3 or not any(is_translation(fc) for fc in action.fcurves):
        return action
    old = bpy.data.actions.get(name)
    if old is not None and old is not action and old.users == 0:
        bpy.data.actions.remove(old)
    copy = action.copy()
    copy.name = name
    for fc in copy.fcurves:
        if not is_translation(fc):
            continue
        for kp in fc.keyframe_points:
            kp.co[1] *= factor
            kp.handle_left[1] *= factor
            kp.handle_right[1] *= factor
        fc.update()
    return copy


def transfer_rig(context, sc, source, target, result, weights=True, motion=True):
    """Create ``<target>.rig`` and bind ``target`` to it; returns (rig object, bones moved, groups copied)."""
    import bpy
    from mathutils import Vector

    arm = source_armature(source)
    if arm is None:
        raise mesh_data.InputError(f"'{source.name}' has no armature (Armature modifier or armature parent)")
    backward_map, forward_map, _, VS, FS, VT, FT = transfer.surface_maps(sc, source, target, result, "a rig transfer")
    forward = forward_map.vertex  # source vertex → nearest target vertex of its image

    # joints in source-local coordinates
    to_source = source.matrix_world.inverted() @ arm.matrix_world
    bones = list(arm.data.bones)
    heads = [to_source @ b.head_local for b in bones]
    tails = [to_source @ b.tail_local for b in bones]
    joints = [tuple(v) for v in heads + tails]
    joint_rings = rings(joints, VS)
    mapped = map_points(joints, VS, VT, forward, joint_rings)
    if skeleton_object.skeleton_object_of(source) is not None and skeleton_object.skeleton_object_of(target):
        skel_s, skel_t = _skeleton_of(sc, source, VS, FS), _skeleton_of(sc, target, VT, FT)
        node_pairs = _matched_nodes(result, np.asarray(skel_s.positions), np.asarray(skel_t.positions))
        if node_pairs:
            body = kabsch_rotation(VS, VT[forward])  # the whole body's turn, for the joints' offsets
            along, on_branch = branch_points(sc, joints, skel_s, skel_t, node_pairs, rotation=body)
            mapped[on_branch] = along[on_branch]

    name = f"{target.name}.rig"
    old = bpy.data.objects.get(name)
    if old is not None:
        if target.parent is old:  # keep where the target is when its old rig goes
            world = target.matrix_world.copy()
            target.parent = None
            target.matrix_world = world
        data = old.data
        bpy.data.objects.remove(old, do_unlink=True)
        if data.users == 0:
            bpy.data.armatures.remove(data)
    rig = bpy.data.objects.new(name, arm.data.copy())
    rig.data.name = name
    (target.users_collection[0] if target.users_collection else context.scene.collection).objects.link(rig)
    rig.matrix_world = target.matrix_world.copy()  # armature space = target-local space
    rig["symcorr_role"] = "rig"
    rig["symcorr_rig_of"] = arm.name

    view_layer = context.view_layer
    previous_active = view_layer.objects.active
    selected = [o for o in view_layer.objects if o.select_get()]
    for o in selected:
        o.select_set(False)
    view_layer.objects.active = rig
    rig.select_set(True)
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        rolls = {b.name: b.roll for b in rig.data.edit_bones}
        n = len(bones)
        z_local = source_bone_z_axes(bones, to_source)
        for i, b in enumerate(bones):
            eb = rig.data.edit_bones[b.name]
            eb.head = Vector(mapped[i])
            eb.tail = Vector(mapped[n + i])
            eb.roll = rolls[b.name]
            R = local_rotation([joint_rings[i], joint_rings[n + i]], VS, VT, forward)
            if R is not None:  # turn the bone's frame with the body around it (see the module comment)
                eb.align_roll(Vector(R @ z_local[i]))
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        rig.select_set(False)
        for o in selected:
            o.select_set(True)
        view_layer.objects.active = previous_active

    copy_pose_settings(arm, rig)
    groups = []
    if weights:
        groups = transfer.transfer_vertex_groups(source, target, backward_map)
    mod = next((m for m in target.modifiers if m.type == 'ARMATURE' and m.name == "SymCorr rig"), None)
    if mod is None:
        mod = target.modifiers.new("SymCorr rig", 'ARMATURE')
    mod.object = rig
    mod.use_vertex_groups = True
    if motion and arm.animation_data is not None and arm.animation_data.action is not None:
        rig.animation_data_create()
        action = arm.animation_data.action
        factor = rig_scale(arm.data.bones, rig.data.bones)
        rig.animation_data.action = scaled_action(action, factor, f"{action.name}.{target.name}")
        assign_action_slot(rig.animation_data, arm.animation_data)
    # The target follows its rig: moving the rig moves the mesh (the world transform is kept).
    world = target.matrix_world.copy()
    target.parent = rig
    target.matrix_parent_inverse = rig.matrix_world.inverted()
    target.matrix_world = world
    return rig, len(bones), groups


def assign_action_slot(dst, src):
    """Blender 4.4+ (slotted actions): an action animates an object only through a slot, and the
    source rig's slot is named after the source, so Blender does not pick it for the new rig. Use
    the slot the source rig plays. Earlier versions have no slots: nothing to do."""
    if not hasattr(dst, "action_slot") or dst.action is None:
        return
    wanted = getattr(src, "action_slot", None)
    slots = list(getattr(dst.action, "slots", []))
    slot = next((s for s in slots if wanted is not None and s.identifier == wanted.identifier), None)
    if slot is None and slots:
        slot = slots[0]
    if slot is not None and dst.action_slot != slot:
        dst.action_slot = slot


def copy_pose_settings(arm, rig):
    """Give every bone of ``rig`` the rotation mode and the constraints of the same bone of ``arm``
    (an action keyed in Euler angles drives Euler channels only; constraints that point at ``arm``
    point at ``rig``)."""
    for pb in arm.pose.bones:
        qb = rig.pose.bones.get(pb.name)
        if qb is None:
            continue
        qb.rotation_mode = pb.rotation_mode
        for c in pb.constraints:
            d = qb.constraints.new(c.type)
            for prop in c.bl_rna.properties:
                if prop.is_readonly or prop.identifier in {"rna_type", "type"}:
                    continue
                try:
                    setattr(d, prop.identifier, getattr(c, prop.identifier))
                except (AttributeError, TypeError, ValueError):
                    pass
            for attr in ("target", "pole_target"):
                if getattr(d, attr, None) is arm:
                    setattr(d, attr, rig)
