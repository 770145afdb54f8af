"""The command-line tool: exit codes, outputs, messages."""
import json
import subprocess


def run(cli, *args):
    return subprocess.run([cli, *args], capture_output=True, text=True)


def test_help_and_unknown_command(cli):
    r = run(cli, "--help")
    assert r.returncode == 0 and "skeleton" in r.stdout
    assert run(cli, "frobnicate").returncode == 1
    r = run(cli, "skeleton", "--help")
    assert r.returncode == 0 and "--obj" in r.stdout


def test_missing_file_is_exit_code_2_with_one_line(cli, tmp_path):
    r = run(cli, "skeleton", str(tmp_path / "nope.off"))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "nope.off" in r.stderr


def test_bad_option_is_usage_error(cli, tmp_path):
    assert run(cli, "skeleton").returncode == 1
    assert run(cli, "skeleton", "a.off", "--target-vertices", "abc").returncode == 1
    assert run(cli, "skeleton", "a.off", "--bogus").returncode == 1
    r = run(cli, "skeleton", "a.off", "--target-vertices", "-1")
    assert r.returncode == 1 and "--target-vertices" in r.stderr
    r = run(cli, "skeleton", "a.off", "--tip-stub", "1.5")  # removed in session 11: refused
    assert r.returncode == 1 and "--tip-stub" in r.stderr


def test_point_cloud_is_exit_code_2(cli, tmp_path):
    p = tmp_path / "cloud.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    r = run(cli, "skeleton", str(p))
    assert r.returncode == 2 and "no faces" in r.stderr


def test_skeleton_writes_json_and_obj(cli, tmp_path, data_dir):
    out = tmp_path / "wolf.json"
    obj = tmp_path / "wolf.obj"
    r = run(cli, "skeleton", f"{data_dir}/tosca/wolf0.off", "-o", str(out), "--obj", str(obj), "--verbose")
    assert r.returncode == 0, r.stderr
    assert "contract" in r.stderr and "total" in r.stderr  # per-stage timings
    sk = json.loads(out.read_text())
    assert sk["format"] == "symcorr.skeleton/1"
    assert len(sk["vertex_node"]) == 4344
    ends = sum(n["kind"] == "end" for n in sk["nodes"])
    assert ends >= 6  # four legs, head, tail
    lines = obj.read_text().splitlines()
    assert sum(l.startswith("v ") for l in lines) == len(sk["nodes"])
    assert sum(l.startswith("l ") for l in lines) == len(sk["edges"])
