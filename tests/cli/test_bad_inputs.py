"""Every bad input a message, not a traceback: each case of ``bad_inputs.CASES`` through the command line
(or the study functions the workflow calls at parse time)."""

from __future__ import annotations

import pytest
from bad_inputs import CASES, materialise, words_ok

from railtrack import cli
from railtrack.errors import ModelError


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_gets_a_message(case, tmp_path, capsys):
    call, argv, (outcome, words) = materialise(case, tmp_path)
    if call is not None:
        with pytest.raises(ModelError) as exc:
            call(*argv)
        assert words_ok(str(exc.value), words), str(exc.value)
        return
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if outcome == "ok":
        assert code == 0, err
        return
    assert code == 2, err
    assert err.startswith("railtrack: error:") or "\nrailtrack: error:" in err, err
    assert words_ok(err, words), err
    assert not (tmp_path / "out.nc").exists()
