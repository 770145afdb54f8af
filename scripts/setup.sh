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

# make_venv DIR REQUIREMENTS CHECK: a virtual environment of Debian's Python 3.11 with the pinned
# closure REQUIREMENTS (installed with --no-deps), remade when the requirements change; CHECK is a
# Python statement that must run in it.
make_venv() {
  local venv="$1" reqs="$2" check="$3"
  if ! cmp -s "$reqs" "$venv/requirements.txt" 2>/dev/null; then
    echo "[setup] virtual environment: $venv ($reqs)"
    rm -rf "$venv"
    /usr/bin/python3 -m venv "$venv"
    "$venv/bin/pip" install -q --no-deps -r "$reqs" 2>&1 | grep -v "^WARNING: Location" || true
    "$venv/bin/python" -c "$check" || { echo "[setup] $reqs did not install"; exit 1; }
    cp "$reqs" "$venv/requirements.txt"
  fi
}

# Blender as a Python module (current LTS, pinned) in a virtual environment, for testing the add-on
# on today's Blender next to Debian's 3.4.
if [ "${SYMCORR_SKIP_BPY:-0}" != "1" ]; then
  make_venv build/venv-bpy scripts/requirements-bpy.txt "import bpy"
  echo "[setup] bpy $(build/venv-bpy/bin/python -c 'import bpy; print(bpy.app.version_string)') in build/venv-bpy"
fi

# The dense-map benchmark's reference (pyFM + ZoomOut), pinned, in its own virtual environment:
# only `scripts/evaluate.py --dense-references` runs it, in a subprocess.
if [ "${SYMCORR_SKIP_BENCH:-0}" != "1" ]; then
  make_venv build/venv-bench scripts/requirements-bench.txt "import pyFM"
  echo "[setup] pyFM $(build/venv-bench/bin/python -c 'from importlib.metadata import version; print(version("pyfmaps"))') in build/venv-bench"
fi
