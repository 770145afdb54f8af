"""Ctrl-C (SIGINT) stops a long native call promptly with KeyboardInterrupt, also without a
progress callback (issue 18)."""
import os
import signal
import subprocess
import sys
import time

BUILD_PYTHON = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "build", "python"))

PREPARE = r"""
V, F = symcorr.make_shape("quadruped", voxel_size=0.005)   # 349k faces: prepare takes about 11 s
print("ready", flush=True)
symcorr.prepare((V, F))
"""

MATCH = r"""
V, F = symcorr.make_shape("hedgehog", voxel_size=0.02, limbs=60)   # 60 alike ends: the match takes seconds
P = symcorr.prepare((V, F))
print("ready", flush=True)
symcorr.match(P, P)
"""


def interrupt(tmp_path, body, delay):
    """Run `body` in a child Python, send SIGINT `delay` s after it prints "ready"; returns what the
    child reported ("interrupted" or "finished") and the seconds from the signal to its end."""
    script = tmp_path / "child.py"
    script.write_text("import sys\nsys.path.insert(0, sys.argv[1])\nimport symcorr\ntry:\n" +
                      "".join("    " + line + "\n" for line in body.strip().splitlines()) +
                      "    print('finished', flush=True)\nexcept KeyboardInterrupt:\n"
                      "    print('interrupted', flush=True)\n")
    p = subprocess.Popen([sys.executable, str(script), BUILD_PYTHON], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(delay)
    t = time.monotonic()
    p.send_signal(signal.SIGINT)
    out = p.communicate(timeout=120)[0]
    return out.strip(), time.monotonic() - t


def test_sigint_stops_prepare_without_a_progress_callback(tmp_path):
    said, waited = interrupt(tmp_path, PREPARE, 1.5)
    assert said == "interrupted"
    # Without the check the call runs to its end (about 10 s more) before Python sees the signal.
    assert waited < 5.0, waited


def test_sigint_stops_a_match(tmp_path):
    said, waited = interrupt(tmp_path, MATCH, 0.5)
    assert said == "interrupted"
    assert waited < 2.0, waited  # the match itself takes about 3.5 s more
