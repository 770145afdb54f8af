"""SymCorr Blender add-on: skeletons and shape correspondence for Blender.

This first version only locates and imports the native ``symcorr`` module and
reports clearly when it is missing or built for another Python; the operators
and panels arrive with the add-on issue.
"""

bl_info = {
    "name": "SymCorr",
    "author": "symcorr developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > SymCorr",
    "description": "Curve skeletons and symmetry-aware shape correspondence",
    "category": "Object",
}

from . import native  # noqa: E402


def register():
    native.load()


def unregister():
    pass
