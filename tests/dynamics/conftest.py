"""Fixtures shared by the modal tests."""

import pytest

from railtrack.model.typed import parse_model
from railtrack.track.assembly import TrackModel


@pytest.fixture(scope="module")
def track_12():
    """12-bay default track (396 DOFs), wheel path and zone over the whole track: (model, TrackModel)."""
    model = {
        "track": {"n_bays": 12},
        "wheel": {"entry_bay": 0, "exit_bay": 12},
        "evaluation": {"first_sleeper": 1, "last_sleeper": 12},
    }
    return model, TrackModel(parse_model(model))
