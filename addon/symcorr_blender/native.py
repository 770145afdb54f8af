"""Locating the compiled ``symcorr`` module without any manual path setting.

Search order: an already importable ``symcorr``; ``<addon>/lib`` (installed
add-on with the module copied beside it); ``<repo>/build/python`` (running from
the source tree). ``load()`` returns the module or raises ``NativeModuleError``
with a message that says what was found and why it cannot be used.
"""
import importlib
import os
import sys

_module = None
_error = None


class NativeModuleError(ImportError):
    pass


def candidate_dirs():
    here = os.path.dirname(os.path.abspath(__file__))
    dirs = [os.path.join(here, "lib"),
            os.path.abspath(os.path.join(here, "..", "..", "build", "python"))]
    env = os.environ.get("SYMCORR_PYTHONPATH")
    if env:
        dirs.insert(0, env)
    return [d for d in dirs if os.path.isdir(os.path.join(d, "symcorr"))]


def load():
    """Import and return ``symcorr``; raise NativeModuleError with a clear reason."""
    global _module, _error
    if _module is not None:
        return _module
    for d in candidate_dirs():
        if d not in sys.path:
            sys.path.insert(0, d)
    try:
        _module = importlib.import_module("symcorr")
        _error = None
        return _module
    except ImportError as exc:
        found = candidate_dirs()
        abi = f"cpython-{sys.version_info.major}{sys.version_info.minor}"
        hint = ""
        for d in found:
            libs = [f for f in os.listdir(os.path.join(d, "symcorr")) if f.startswith("_native")]
            if libs and not any(abi in f for f in libs):
                hint = f" (found {libs[0]} in {d}, but Blender runs Python {sys.version.split()[0]}: rebuild the module for {abi})"
        _error = f"symcorr native module not available: {exc}{hint}"
        raise NativeModuleError(_error) from exc


def error_message():
    """Last load error, or None."""
    return _error
