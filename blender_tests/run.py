"""Run the Blender test-suite: blender -b --factory-startup -P blender_tests/run.py -- [pytest args]

Exits Blender with pytest's exit code (0 = all passed) so CI fails on any failure.
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [here]
import pytest  # noqa: E402

code = pytest.main(["-q", "-p", "no:cacheprovider", *args])
sys.stdout.flush()
os._exit(int(code))
