"""Bad mesh files and outputs through the Python module and the CLI: one true message each,
nothing half-written (issue 18)."""
import pathlib
import subprocess

import numpy as np
import pytest

TET = "OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"


def error_of(symcorr, text, name, tmp_path):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    with pytest.raises(symcorr.Error) as exc:
        symcorr.read_mesh(p)
    return str(exc.value)


def test_each_bad_file_class_has_its_own_message(symcorr, tmp_path):
    cases = {
        "cut.off": (TET[:-3], "vertex 2 of face 3"),
        "huge.off": ("OFF\n2000000000 2000000000 0\n0 0 0\n", "truncated or its header is wrong"),
        "negative.off": ("OFF\n-4 4 0\n", "out of range"),
        "overflow.off": (TET.replace("1.0 0.0 0.0", "1e999 0.0 0.0"), "overflows a double"),
        "nan.off": (TET.replace("1.0 0.0 0.0", "nan 0.0 0.0"), "non-finite"),
        "empty_body.off": ("OFF\n0 0 0\n", "0 vertices"),
        "index.obj": ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n", "refers to vertex 5"),
    }
    for name, (text, part) in cases.items():
        message = error_of(symcorr, text, name, tmp_path)
        assert part in message, (name, message)
        assert name in message  # the file is named
        assert error_of(symcorr, text, name, tmp_path) == message  # and the message is stable


def test_coordinates_keep_double_precision_and_comments_before_off_are_valid(symcorr, tmp_path):
    p = tmp_path / "far.off"
    p.write_text("# far away\n" + TET.replace("0.0 0.0 0.0", "1000000000.281526 0.0 0.0", 1))
    V, F = symcorr.read_mesh(p)  # a pathlib.Path is accepted
    assert V[0, 0] == 1000000000.281526 and len(F) == 4


def test_a_directory_is_reported_as_a_directory(symcorr, tmp_path):
    d = tmp_path / "looks_like.off"
    d.mkdir()
    with pytest.raises(symcorr.IOError, match="is a directory"):
        symcorr.read_mesh(str(d))


def test_paths_must_be_text(symcorr):
    with pytest.raises(TypeError, match="os.PathLike"):
        symcorr.read_mesh(42)


def test_parse_mesh_reads_bytes_in_memory(symcorr):
    V, F = symcorr.parse_mesh(TET.encode(), "off")
    assert V.shape == (4, 3) and F.shape == (4, 3)
    with pytest.raises(symcorr.InvalidInputError, match="truncated"):
        symcorr.parse_mesh(TET.encode()[:30], "off")


def test_write_mesh_replaces_whole_files_only(symcorr, tmp_path):
    V, F = symcorr.parse_mesh(TET.encode(), "off")
    out = tmp_path / "out.off"
    symcorr.write_mesh(out, V, F)
    before = out.read_bytes()
    with pytest.raises(symcorr.Error):  # bad faces: nothing is written
        symcorr.write_mesh(out, V, np.array([[0, 1, 9]], dtype=np.int32))
    assert out.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["out.off"]  # no temporary file left
    with pytest.raises(symcorr.IOError, match="does not exist"):
        symcorr.write_mesh(tmp_path / "missing" / "x.off", V, F)


def test_cli_checks_outputs_and_arguments_before_the_work(cli, tmp_path):
    mesh = tmp_path / "tet.off"
    mesh.write_text(TET)
    r = subprocess.run([cli, "skeleton", str(mesh), "-o", str(tmp_path / "no" / "s.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "does not exist" in r.stderr
    good = tmp_path / "m.json"
    good.write_text("earlier result")
    r = subprocess.run([cli, "match", str(mesh), str(mesh), "-o", str(good), "--check-pairs", "x"],
                       capture_output=True, text=True)
    assert r.returncode == 1 and good.read_text() == "earlier result"
    cut = tmp_path / "cut.off"
    cut.write_text(TET[:-3])
    r = subprocess.run([cli, "match", str(cut), str(mesh), "-o", str(good)], capture_output=True, text=True)
    assert r.returncode == 2 and "vertex 2 of face 3" in r.stderr and good.read_text() == "earlier result"


def test_options_are_validated_once_with_one_message(symcorr, cli, tmp_path):
    V, F = symcorr.make_shape("stick", voxel_size=0.04)
    with pytest.raises(symcorr.InvalidInputError) as exc:
        symcorr.extract_skeleton(V, F, quality=float("nan"))
    message = str(exc.value)
    assert "quality_speed_tradeoff" in message
    for bad in ({"target_vertices": -5}, {"max_iterations": 0}, {"merge_ratio": -1.0}):
        with pytest.raises(symcorr.InvalidInputError):
            symcorr.extract_skeleton(V, F, **bad)
    mesh = tmp_path / "stick.off"
    symcorr.write_mesh(mesh, V, F)
    r = subprocess.run([cli, "skeleton", str(mesh), "--quality", "nan", "-o", str(tmp_path / "s.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and message in r.stderr  # the same message as in Python
    assert not (tmp_path / "s.json").exists()
    P = symcorr.prepare(pathlib.Path(mesh))  # a pathlib.Path is accepted here too
    with pytest.raises(symcorr.InvalidInputError, match="sa_iterations"):
        symcorr.match(P, P, tolerances={"sa_iterations": 1e12})
    with pytest.raises(symcorr.InvalidInputError, match="out of range"):
        symcorr.explain(P, P, [(0, 99)])
