"""Shared test helpers (kept small)."""

import pytest

from railtrack.io.studyconfig import deep_update as _deep_update


@pytest.fixture
def short_model():
    """Factory for a model dict of ``n_bays`` bays whose wheel path and evaluated zone span the
    whole track (so that ``validate_model`` accepts short verification tracks).

    ``short_model(4, track={"pad": {"stiffness": 1e8}})`` deep-merges the extra track settings.
    """

    def make(n_bays: int, track: dict | None = None) -> dict:
        model = {
            "track": {"n_bays": n_bays},
            "wheel": {"entry_bay": 0, "exit_bay": n_bays},
            "evaluation": {"first_sleeper": 1, "last_sleeper": n_bays},
        }
        return _deep_update(model, {"track": track or {}})

    return make
