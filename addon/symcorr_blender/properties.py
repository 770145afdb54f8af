"""Settings and stored results (saved with the .blend).

``Scene.symcorr``: the panel's Source / Target fields, matching options and the last message.
``Object.symcorr_links``: on a links object, one record per drawn link (feature
ids, kinds, score, world endpoints); ``Object.symcorr_active_link`` selects one
for inspection. The full result JSON lives in the custom property
``symcorr_match`` of the source, the target and the links object.
"""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, FloatVectorProperty,
                       IntProperty, PointerProperty, StringProperty)


def _toggle_structure(self, context):
    for obj in bpy.data.objects:
        if obj.get("symcorr_role") == "structure":
            obj.hide_viewport = not self.show_structure
            obj.hide_render = not self.show_structure


def _inspect_active(self, context):
    from . import inspection

    inspection.highlight(context, self, self.symcorr_active_link)


def _is_user_mesh(self, obj):
    return obj.type == 'MESH' and obj.get("symcorr_role") is None


class SymCorrSettings(bpy.types.PropertyGroup):
    source_object: PointerProperty(
        name="Source", type=bpy.types.Object, poll=_is_user_mesh,
        description="Mesh matched and transferred from. Set with Target to work without selecting; "
                    "empty: the selected mesh that is not active")
    target_object: PointerProperty(
        name="Target", type=bpy.types.Object, poll=_is_user_mesh,
        description="Mesh matched and transferred to. Set with Source to work without selecting; "
                    "empty: the active mesh")
    mode: EnumProperty(
        name="Mode",
        items=[("thesis", "Thesis", "Symmetry-aware partial correspondence (all stages of the thesis)"),
               ("electors", "Electors", "Baseline of Au et al. 2010: no symmetry or structure stages")],
        default="thesis")
    partial: BoolProperty(name="Partial", default=True,
                          description="Allow feature nodes to stay unmatched (match to nothing)")
    orientation: BoolProperty(name="Left/right", default=True,
                              description="Orientation test: reject mirrored (left/right swapped) configurations")
    max_tree_nodes: IntProperty(name="Search budget", default=300000, min=1000, max=100000000,
                                description="Maximum number of search-tree nodes visited")
    custom_tolerances: BoolProperty(name="Custom tolerances", default=False,
                                    description="Use the tolerances below instead of the engine defaults")
    # The engine's defaults (symcorr.default_tolerances(); a Blender test keeps them equal), so that
    # ticking "Custom tolerances" changes nothing until a value is edited.
    centricity_tolerance: FloatProperty(name="Centricity", default=0.35, min=0.0, max=10.0)
    trunk_tolerance: FloatProperty(name="Trunk distance", default=0.5, min=0.0, max=10.0)
    path_length_tolerance: FloatProperty(name="Path length", default=0.5, min=0.0, max=10.0)
    path_radius_tolerance: FloatProperty(name="Path radius", default=0.6, min=0.0, max=10.0)
    rotation_distortion_tolerance: FloatProperty(name="Rotation distortion", default=2.5, min=0.0, max=10.0)
    cache_dir: StringProperty(name="Cache folder", subtype='DIR_PATH', default="",
                              description="Prepared-shape cache shared with 'symcorr prepare' and 'symcorr batch': a "
                                          "shape found there is neither extracted nor prepared again (empty: none)")
    draw_after_match: BoolProperty(name="Draw links after matching", default=True)
    show_labels: BoolProperty(name="Labels", default=False, description="Number each link with a text object")
    show_structure: BoolProperty(name="Show structure", default=True, update=_toggle_structure)
    last_message: StringProperty(name="Last message", default="")
    last_error: StringProperty(name="Last error", default="")


class SymCorrLink(bpy.types.PropertyGroup):
    source: IntProperty(name="Source feature")
    target: IntProperty(name="Target feature")
    source_kind: StringProperty(name="Source kind")
    target_kind: StringProperty(name="Target kind")
    score: FloatProperty(name="Score")
    source_position: FloatVectorProperty(name="Source position", size=3)
    target_position: FloatVectorProperty(name="Target position", size=3)


classes = (SymCorrSettings, SymCorrLink)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.symcorr = PointerProperty(type=SymCorrSettings)
    bpy.types.Object.symcorr_links = CollectionProperty(type=SymCorrLink)
    bpy.types.Object.symcorr_active_link = IntProperty(name="Active link", default=-1, min=-1,
                                                       update=_inspect_active)


def unregister():
    del bpy.types.Object.symcorr_active_link
    del bpy.types.Object.symcorr_links
    del bpy.types.Scene.symcorr
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
