"""The dense-map benchmark's reference: pyFM (Magnet, Ovsjanikov) functional map from WKS
descriptors on 35 eigenfunctions, refined by ZoomOut to 150, as in the issue that asked for the
comparison. Run by ``scripts/evaluate.py --dense-references`` in build/venv-bench (made by
scripts/setup.sh, scripts/requirements-bench.txt) as a subprocess:

    build/venv-bench/bin/python scripts/pyfm_map.py IN.npz OUT.npz

IN holds VS, FS (source) and VT, FT (target); OUT gets ``to_target`` (for every source vertex a
target vertex) and ``seconds`` (the whole pipeline, eigenbases included)."""
import sys
import time

import numpy as np
from pyFM.functional import FunctionalMapping
from pyFM.mesh import TriMesh


def main(argv):
    data = np.load(argv[1])
    t0 = time.perf_counter()
    # mesh1 = target, mesh2 = source: pyFM's point map goes from mesh2 to mesh1.
    m1 = TriMesh(data["VT"], data["FT"], area_normalize=True, center=True)
    m2 = TriMesh(data["VS"], data["FS"], area_normalize=True, center=True)
    fm = FunctionalMapping(m1, m2)
    fm.preprocess(n_descr=100, descr_type="WKS", k_process=200)
    fm.fit(K=(35, 35), w_descr=1e0, w_lap=1e-2, w_dcomm=1e-1, w_orient=0)
    zo = fm.zoomout_refine(nit=115, step=1)
    to_target = fm.get_p2p(FM=zo)
    np.savez(argv[2], to_target=np.asarray(to_target, dtype=np.int64), seconds=time.perf_counter() - t0)


if __name__ == "__main__":
    main(sys.argv)
