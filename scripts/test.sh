#!/usr/bin/env bash
# Sets up (packages + build) and runs ALL tests: C++ (ctest/GoogleTest),
# Python (pytest on the binding), Blender (pytest inside Debian's blender -b, and on
# the bpy module of the current LTS), and the parsers under the sanitizers with a
# 5-second fuzz run per parser.
# Exits non-zero when any suite fails.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1

export PYTHONPATH="$PWD/build/python${PYTHONPATH:+:$PYTHONPATH}"
status=0

echo "== C++ tests (ctest) =="
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900 || status=1

echo "== Python tests (pytest) =="
/usr/bin/python3 -m pytest -q native/python/tests || status=1

echo "== Blender tests (pytest inside blender -b) =="
blender -b --factory-startup -noaudio -P blender_tests/run.py -- blender_tests || status=1

if [ -x build/venv-bpy/bin/python ]; then
  echo "== Blender tests on the bpy module (current LTS, build/venv-bpy) =="
  build/venv-bpy/bin/python -m pytest -q -p no:cacheprovider blender_tests || status=1
else
  echo "== Blender tests on the bpy module: skipped (SYMCORR_SKIP_BPY=1) =="
fi

echo "== Parsers under ASan + UBSan, and a bounded fuzz run (scripts/fuzz.sh) =="
bash scripts/fuzz.sh 5 || status=1

if [ $status -ne 0 ]; then echo "== SOME TESTS FAILED =="; else echo "== all test suites passed =="; fi
exit $status
