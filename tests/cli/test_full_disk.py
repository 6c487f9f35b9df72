"""A real full disk (a small tmpfs, not a monkeypatch): a run or a figure written onto it gets a message naming
the file, and leaves no half-written file. Needs root and a working ``mount -t tmpfs``; skipped otherwise."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

from railtrack import cli

SIZE = 512 * 1024  # bytes of the tmpfs
LEFT = 24 * 1024  # bytes left free: less than a run file or a figure needs


@pytest.fixture
def nearly_full(tmp_path):
    """A tmpfs of SIZE bytes with a filler leaving about LEFT free; unmounted after the test."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("needs root and mount")
    mnt = tmp_path / "full"
    mnt.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={SIZE}", "tmpfs", str(mnt)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"mount -t tmpfs failed: {done.stderr.decode().strip()}")
    try:
        free = shutil.disk_usage(mnt).free
        (mnt / "filler").write_bytes(b"\0" * max(free - LEFT, 0))
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def _left(mnt):
    return sorted(p.name for p in mnt.iterdir())


def test_a_run_onto_a_full_disk_gets_a_message_and_leaves_no_file(nearly_full, tmp_path, capsys):
    from bad_inputs import small

    (tmp_path / "m.yaml").write_text(small())
    code = cli.main(["simulate", str(tmp_path / "m.yaml"), "-o", str(nearly_full / "out.nc"), "-q"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and "railtrack: error:" in err and "out.nc" in err, err
    assert "full" in err or "No space left" in err, err
    assert _left(nearly_full) == ["filler"]  # no half-written run, no temporary file


def test_a_figure_onto_a_full_disk_gets_a_message_and_leaves_no_file(nearly_full, tmp_path, capsys):
    from bad_run_files import run_file

    run_file()(tmp_path / "r.nc")
    code = cli.main(["plot", str(tmp_path / "r.nc"), "-o", str(nearly_full / "f.png")])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and "cannot write figure" in err and "f.png" in err, err
    assert _left(nearly_full) == ["filler"]
