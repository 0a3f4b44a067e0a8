"""Every file here is a malformed scenario whose first lines say why, the exit code, and the
exact error line `mjsync run` must print; none may write into the current directory."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mjsync.cli import main
from mjsync.scenario import MAX_FILE_BYTES

HERE = Path(__file__).parent
CASES = sorted(HERE.glob("*.yaml"))


def header(path: Path) -> tuple[int, str]:
    """(exit code, error line with {file} for the path) from the file's first three lines."""
    why, code, error = path.read_bytes().split(b"\n")[:3]
    assert why.startswith(b"# bad input: "), path
    return int(code.removeprefix(b"# exit: ")), error.removeprefix(b"# error: ").decode()


def run_in_empty_dir(args: list[str], tmp_path: Path, monkeypatch, capsys) -> tuple[int, str]:
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    code = main(args)
    assert list(cwd.iterdir()) == []  # nothing written where the user stands (MUJOCO_LOG.TXT)
    return code, capsys.readouterr().err


def test_there_are_at_least_40_cases() -> None:
    assert len(CASES) >= 40


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_bad_input_gives_its_exact_error(path: Path, tmp_path, monkeypatch, capsys) -> None:
    want_code, want = header(path)
    out = tmp_path / "out"
    code, err = run_in_empty_dir(
        ["run", str(path), "--out", str(out), "--no-record"], tmp_path, monkeypatch, capsys
    )
    assert (code, err) == (want_code, f"error: {want.replace('{file}', str(path))}\n")
    if code == 2:  # refused before anything ran
        assert not out.exists()
    else:  # a run-time failure: what ran is written, marked
        m = json.loads((out / "metrics.json").read_text())
        assert m["partial"] is True and (m["diverged"] or m["failed"])
        assert (out / "trajectory.npz").is_file()


@pytest.mark.parametrize(
    ("make", "reason"),
    [
        (lambda d: d / "missing.yaml", "cannot read file: No such file or directory"),
        (lambda d: d, "cannot read file: Is a directory"),
        (lambda d: Path("/dev/zero"), f"larger than {MAX_FILE_BYTES // 2**20} MiB: not a scenario"),
    ],
    ids=["missing", "directory", "endless"],
)
def test_files_that_cannot_be_scenarios(make, reason, tmp_path, monkeypatch, capsys) -> None:
    path = make(tmp_path)
    code, err = run_in_empty_dir(["run", str(path), "--no-record"], tmp_path, monkeypatch, capsys)
    assert (code, err) == (2, f"error: {path}: {reason}\n")


def test_a_file_over_the_size_cap(tmp_path, monkeypatch, capsys) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("description: " + "x" * MAX_FILE_BYTES + "\n")
    code, err = run_in_empty_dir(["run", str(path), "--no-record"], tmp_path, monkeypatch, capsys)
    assert (code, err) == (2, f"error: {path}: larger than 4 MiB: not a scenario\n")
