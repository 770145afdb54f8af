"""SymCorr Blender add-on: editable curve skeletons and symmetry-aware shape correspondence.

3D View ▸ Sidebar ▸ SymCorr. Operators (``bpy.ops.symcorr.*``): extract_skeleton,
update_skeleton, import_skeleton, export_skeleton, show_structure, match_selected,
draw_links, inspect_link, clear. Headless: ``blender -b -P <this folder>/cli.py -- --help``.
The compiled ``symcorr`` module is found without any path setting (see native.py);
when it is missing the panel says why and the operators report it.
"""

bl_info = {
    "name": "SymCorr",
    "author": "symcorr developers",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > SymCorr",
    "description": "Curve skeletons and symmetry-aware partial shape correspondence",
    "doc_url": "",
    "category": "Object",
}

from . import native  # noqa: E402

_modules = None


def _submodules():
    from . import operators, panels, properties

    return (properties, operators, panels)


def register():
    global _modules
    try:
        native.load()
    except native.NativeModuleError as exc:  # the panel shows it; operators report it
        print(f"[symcorr] {exc}")
    _modules = _submodules()
    for m in _modules:
        m.register()


def unregister():
    global _modules
    for m in reversed(_modules or _submodules()):
        m.unregister()
    _modules = None
