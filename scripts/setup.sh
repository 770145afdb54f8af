#!/usr/bin/env bash
# Installs every Debian package symcorr needs (idempotent, as root on Debian 12)
# and configures + builds the project into build/.
#   SYMCORR_BUILD_TYPE=Debug|Release (default Release)   SYMCORR_SANITIZE=ON|OFF
#   SYMCORR_SKIP_APT=1 skips the package step (already installed).
#   SYMCORR_SKIP_BPY=1 skips the bpy virtual environment (build/venv-bpy, scripts/requirements-bpy.txt).
#   SYMCORR_SKIP_BENCH=1 skips the benchmark references' environment (build/venv-bench,
#   scripts/requirements-bench.txt: pyFM for `evaluate.py --dense-references`).
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev zlib1g-dev
  nlohmann-json3-dev libnanoflann-dev libspectra-dev
  libgtest-dev libgmock-dev
  python3 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
  blender xvfb python3-matplotlib libcgal-demo
  clang libclang-rt-14-dev
  python3-distributed
)

if [ "${SYMCORR_SKIP_APT:-0}" != "1" ]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "[setup] installing: ${missing[*]}"
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    echo "[setup] all ${#PACKAGES[@]} Debian packages present"
  fi
fi

BUILD_TYPE="${SYMCORR_BUILD_TYPE:-Release}"
SANITIZE="${SYMCORR_SANITIZE:-OFF}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DSYMCORR_SANITIZE="$SANITIZE" \
      -DPython_EXECUTABLE=/usr/bin/python3 > build.log 2>&1 || { cat build.log; exit 1; }
JOBS="${SYMCORR_JOBS:-$(nproc)}"
cmake --build build -j "$JOBS" 2>&1 | tee -a build.log | grep -E "error|warning: unused|FAILED|^\[[0-9]+/[0-9]+\] Linking" || true
test "${PIPESTATUS[0]}" -eq 0 || { echo "[setup] build failed, see build.log"; exit 1; }
echo "[setup] built: build/bin/symcorr, build/python/symcorr"

# Blender as a Python module (current LTS, pinned) in a virtual environment, for testing the add-on
# on today's Blender next to Debian's 3.4. Reinstalled when the requirements change.
if [ "${SYMCORR_SKIP_BPY:-0}" != "1" ]; then
  VENV=build/venv-bpy
  if ! cmp -s scripts/requirements-bpy.txt "$VENV/requirements.txt" 2>/dev/null; then
    echo "[setup] bpy virtual environment: $VENV (scripts/requirements-bpy.txt)"
    rm -rf "$VENV"
    /usr/bin/python3 -m venv "$VENV"
    "$VENV/bin/pip" install -q --no-deps -r scripts/requirements-bpy.txt 2>&1 | grep -v "^WARNING: Location" || true
    "$VENV/bin/python" -c "import bpy" || { echo "[setup] bpy did not install"; exit 1; }
    cp scripts/requirements-bpy.txt "$VENV/requirements.txt"
  fi
  echo "[setup] bpy $("$VENV/bin/python" -c 'import bpy; print(bpy.app.version_string)') in $VENV"
fi

# The dense-map benchmark's reference (pyFM + ZoomOut), pinned, in its own virtual environment:
# only `scripts/evaluate.py --dense-references` runs it, in a subprocess. Reinstalled when the
# requirements change.
if [ "${SYMCORR_SKIP_BENCH:-0}" != "1" ]; then
  VENV=build/venv-bench
  if ! cmp -s scripts/requirements-bench.txt "$VENV/requirements.txt" 2>/dev/null; then
    echo "[setup] benchmark references: $VENV (scripts/requirements-bench.txt)"
    rm -rf "$VENV"
    /usr/bin/python3 -m venv "$VENV"
    "$VENV/bin/pip" install -q --no-deps -r scripts/requirements-bench.txt 2>&1 | grep -v "^WARNING: Location" || true
    "$VENV/bin/python" -c "import pyFM" || { echo "[setup] pyFM did not install"; exit 1; }
    cp scripts/requirements-bench.txt "$VENV/requirements.txt"
  fi
  echo "[setup] pyFM $("$VENV/bin/python" -c 'import pyFM; from importlib.metadata import version; print(version("pyfmaps"))' 2>/dev/null) in $VENV"
fi
