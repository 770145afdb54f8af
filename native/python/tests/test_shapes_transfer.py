"""make_shape, the progress callback of prepare, landmark_map, joint_edges."""
import numpy as np
import pytest

import symcorr


def test_make_shape_gives_closed_meshes_with_the_expected_ends():
    V, F = symcorr.make_shape("humanoid", 0.035)
    report = symcorr.validate_mesh(V, F)
    assert report["is_closed"] and report["n_components"] == 1
    sk, _ = symcorr.extract_skeleton(V, F)
    assert sk.kinds.count("end") == 5
    with pytest.raises(ValueError, match="unknown shape"):
        symcorr.make_shape("dragon")
    with pytest.raises(ValueError, match="voxel_size"):
        symcorr.make_shape("humanoid", 0.0)


def test_prepare_reports_progress_in_order():
    V, F = symcorr.make_shape("humanoid", 0.035)
    seen = []
    symcorr.prepare((V, F), progress=lambda stage, f: seen.append((stage, f)))
    prepare = [f for s, f in seen if s == "prepare"]
    assert prepare == sorted(prepare) and prepare[-1] == 1.0
    assert any(s != "prepare" for s, _ in seen)  # the skeleton stages report too


def test_progress_exception_propagates():
    V, F = symcorr.make_shape("humanoid", 0.035)

    def stop(stage, f):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        symcorr.prepare((V, F), progress=stop)


def test_landmark_map_identity_and_errors():
    V, F = symcorr.make_shape("quadruped", 0.035)
    lm = [0, 500, 1000, 1500, 2000, 2500]
    m, residual = symcorr.landmark_map(V, F, V, F, [(v, v) for v in lm])
    assert m.shape == (len(V),) and residual.shape == (len(V),)
    assert np.mean(m == np.arange(len(V))) > 0.95
    with pytest.raises(ValueError, match="at least"):
        symcorr.landmark_map(V, F, V, F, [(0, 0)])
    with pytest.raises(ValueError, match="out of range"):
        symcorr.landmark_map(V, F, V, F, [(0, 0), (1, 1), (len(V), 2)])


def test_joint_edges_round_trip_and_range_check():
    s = symcorr.Skeleton()
    s.positions = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], dtype=float)
    s.edges = np.array([[0, 1], [1, 2]], dtype=np.int32)
    s.joint_edges = [1]
    assert s.joint_edges == [1]
    with pytest.raises(ValueError, match="out of range"):
        s.joint_edges = [5]
