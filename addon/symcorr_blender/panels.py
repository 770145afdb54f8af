"""The SymCorr tab of the 3D View sidebar."""
import bpy

from . import inspection, links, native, skeleton_object


class SYMCORR_UL_links(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.label(text=f"{index}: {item.source} {item.source_kind[:1]} → {item.target} {item.target_kind[:1]}")
        row.label(text=f"{item.score:.2f}")


class SYMCORR_PT_main(bpy.types.Panel):
    bl_label = "SymCorr"
    bl_idname = "SYMCORR_PT_main"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "SymCorr"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.symcorr
        try:
            module = native.load()
        except native.NativeModuleError as exc:
            box = layout.box()
            box.alert = True
            box.label(text="Native module missing", icon='ERROR')
            for line in _wrap(str(exc), 34):
                box.label(text=line)
            return

        box = layout.box()
        box.label(text="Skeleton", icon='OUTLINER_OB_ARMATURE')
        row = box.row(align=True)
        row.operator("symcorr.extract_skeleton", text="Extract")
        row.operator("symcorr.update_skeleton", text="Update")
        row = box.row(align=True)
        row.operator("symcorr.import_skeleton", text="Import", icon='IMPORT')
        row.operator("symcorr.export_skeleton", text="Export", icon='EXPORT')
        obj = context.active_object
        mesh = obj.parent if obj is not None and obj.get("symcorr_role") == "skeleton" else obj
        if mesh is not None and mesh.type == 'MESH':
            sk = skeleton_object.skeleton_object_of(mesh)
            if sk is not None:
                edited = " (edited: Update)" if obj.mode != 'EDIT' and skeleton_object.is_edited(sk) else ""
                box.label(text=f"{sk.name}: {len(sk.data.vertices)} nodes{edited}")

        box = layout.box()
        box.label(text="Structure", icon='MOD_MIRROR')
        row = box.row(align=True)
        row.operator("symcorr.show_structure")
        row.prop(settings, "show_structure", text="", icon='HIDE_OFF' if settings.show_structure else 'HIDE_ON')

        box = layout.box()
        box.label(text="Match", icon='ARROW_LEFTRIGHT')
        col = box.column(align=True)
        col.prop(settings, "source_object")
        col.prop(settings, "target_object")
        if settings.source_object is None and settings.target_object is None:
            col.label(text="Empty: the selection")
        box.prop(settings, "mode", expand=True)
        row = box.row()
        row.prop(settings, "partial")
        row.prop(settings, "orientation")
        box.prop(settings, "max_tree_nodes")
        box.prop(settings, "cache_dir", text="Cache")
        box.prop(settings, "custom_tolerances")
        if settings.custom_tolerances:
            col = box.column(align=True)
            for name in ("centricity_tolerance", "trunk_tolerance", "path_length_tolerance", "path_radius_tolerance",
                         "rotation_distortion_tolerance"):
                col.prop(settings, name)
        row = box.row()
        row.prop(settings, "draw_after_match", text="Draw links")
        row.prop(settings, "show_labels")
        box.operator("symcorr.match_selected", icon='PLAY')
        row = box.row(align=True)
        row.operator("symcorr.draw_links")
        row.operator("symcorr.clear", text="Clear")

        box = layout.box()
        box.label(text="Transfer to active", icon='MOD_DATA_TRANSFER')
        col = box.column(align=True)
        col.operator("symcorr.transfer", text="Weights & Attributes")
        col.operator("symcorr.transfer", text="Back to Source", icon='LOOP_BACK').reverse = True
        col.operator("symcorr.transfer_rig", text="Rig & Motion", icon='ARMATURE_DATA')

        links_obj = links.links_object_for(context)
        if links_obj is not None and len(links_obj.symcorr_links):
            box = layout.box()
            box.label(text=links_obj.name, icon='LINKED')
            box.template_list("SYMCORR_UL_links", "", links_obj, "symcorr_links", links_obj, "symcorr_active_link",
                              rows=4)
            i = links_obj.symcorr_active_link
            if 0 <= i < len(links_obj.symcorr_links):
                for line in _wrap(inspection.describe(links_obj, i), 34):
                    box.label(text=line)
                box.operator("symcorr.remove_link", text="Remove Link", icon='X').index = i
            if context.active_object is links_obj and links_obj.mode == 'EDIT':
                box.operator("symcorr.inspect_link", text="Inspect selected edge").index = -1

        if settings.last_error:
            box = layout.box()
            box.alert = True
            for k, line in enumerate(_wrap(settings.last_error, 34)):
                box.label(text=line, icon='ERROR' if k == 0 else 'NONE')
        elif settings.last_message:
            for line in _wrap(settings.last_message, 34)[:8]:
                layout.label(text=line)
        layout.label(text=f"symcorr {getattr(module, '__version__', '?')}")


def _wrap(text, width):
    words, lines, cur = text.split(), [], ""
    for w in words:
        if len(cur) + len(w) + 1 > width and cur:
            lines.append(cur)
            cur = w
        else:
            cur = f"{cur} {w}".strip()
    if cur:
        lines.append(cur)
    return lines or [""]


classes = (SYMCORR_UL_links, SYMCORR_PT_main)


register, unregister = bpy.utils.register_classes_factory(classes)
