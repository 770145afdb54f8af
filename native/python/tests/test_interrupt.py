"""Ctrl-C (SIGINT) stops a long native call promptly with KeyboardInterrupt, also without a
progress callback (issue 18)."""
import os
import signal
import subprocess
import sys
import time

CHILD = r"""
import sys, time
sys.path.insert(0, sys.argv[1])
import symcorr
V, F = symcorr.make_shape("quadruped", voxel_size=0.005)   # 349k faces: prepare takes about 11 s
print("ready", flush=True)
t = time.monotonic()
try:
    symcorr.prepare((V, F))
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_sigint_stops_prepare_without_a_progress_callback(tmp_path):
    build_python = os.path.join(os.path.dirname(__file__), "..", "..", "..", "build", "python")
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    p = subprocess.Popen([sys.executable, str(script), os.path.abspath(build_python)], stdout=subprocess.PIPE,
                         text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    t = time.monotonic()
    p.send_signal(signal.SIGINT)
    out = p.communicate(timeout=120)[0]
    waited = time.monotonic() - t
    assert out.strip() == "interrupted"
    # Without the check the call runs to its end (about 10 s more) before Python sees the signal.
    assert waited < 5.0, waited


MATCH_CHILD = r"""
import sys, time
sys.path.insert(0, sys.argv[1])
import symcorr
V, F = symcorr.make_shape("hedgehog", voxel_size=0.02, limbs=60)   # 60 alike ends: the match takes seconds
P = symcorr.prepare((V, F))
print("ready", flush=True)
try:
    symcorr.match(P, P, tolerances={"sa_iterations": 200})
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_sigint_stops_a_match(tmp_path):
    build_python = os.path.join(os.path.dirname(__file__), "..", "..", "..", "build", "python")
    script = tmp_path / "match_child.py"
    script.write_text(MATCH_CHILD)
    p = subprocess.Popen([sys.executable, str(script), os.path.abspath(build_python)], stdout=subprocess.PIPE,
                         text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    t = time.monotonic()
    p.send_signal(signal.SIGINT)
    out = p.communicate(timeout=120)[0]
    waited = time.monotonic() - t
    assert out.strip() == "interrupted"
    assert waited < 2.0, waited  # the match itself takes about 3.5 s more
