"""Every bad input a message, not a traceback: each case of ``bad_inputs.CASES`` through the command line
(or the study functions the workflow calls at parse time). No case may lose a file that was there before
(an earlier result, a figure, the input itself)."""

from __future__ import annotations

import errno

import pytest
from bad_inputs import CASES, materialise, snapshot, words_ok

from railtrack import cli
from railtrack.errors import ModelError


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_gets_a_message(case, tmp_path, capsys):
    call, argv, (outcome, words) = materialise(case, tmp_path)
    before = snapshot(tmp_path)
    existed = {p.name for p in tmp_path.iterdir()}  # also FIFOs and folders
    if call is not None:
        with pytest.raises(ModelError) as exc:
            call(*argv)
        assert words_ok(str(exc.value), words), str(exc.value)
        return
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert {k: v for k, v in snapshot(tmp_path).items() if k in before} == before  # nothing lost
    if outcome in ("ok", "warn"):
        assert code == 0, err
        assert words_ok(err, words), err  # a warning names the key and why
        return
    assert code == 2, err
    assert err.startswith("railtrack: error:") or "\nrailtrack: error:" in err, err
    assert words_ok(err, words), err
    for out in ("out.nc", "out.png"):
        assert out in existed or not (tmp_path / out).exists()


def test_a_full_disk_gets_a_message_and_leaves_no_file(tmp_path, capsys, monkeypatch):
    """netCDF4 reports ENOSPC as RuntimeError 'NetCDF: HDF error'; the message says the disk is full."""
    import shutil
    from collections import namedtuple

    from bad_inputs import small

    import railtrack.io.netcdf as netcdf

    (tmp_path / "m.yaml").write_text(small())

    def full(result, path):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(netcdf, "write_run", full)
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(1e9, 1e9, 0))
    assert cli.main(["simulate", str(tmp_path / "m.yaml"), "-o", str(tmp_path / "out.nc"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "cannot write" in err and "the disk is full" in err and "Traceback" not in err
    assert not (tmp_path / "out.nc").exists()


def test_a_real_enospc_from_the_atomic_write_gets_a_message(tmp_path, capsys, monkeypatch):
    """An OSError ENOSPC from the rename / write of the figure becomes a message naming the file."""
    from bad_run_files import run_file

    import railtrack.plotting.style as style

    run_file()(tmp_path / "r.nc")

    def full(fig, path, dpi=110):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(style, "save", full)
    import railtrack.plotting.histories as histories

    monkeypatch.setattr(histories, "save", full)
    assert cli.main(["plot", str(tmp_path / "r.nc"), "-o", str(tmp_path / "f.png")]) == 2
    err = capsys.readouterr().err
    assert "cannot write figure" in err and "No space left on device" in err
