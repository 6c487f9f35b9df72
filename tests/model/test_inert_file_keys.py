"""Keys written in a model file that the model's own options ignore are warned about by name when it is read."""

from __future__ import annotations

import warnings

import pytest
import yaml

from railtrack.io.modelfile import dump_model, read_model
from railtrack.model.inert import RailtrackInertKeyWarning


def _read(tmp_path, data, name="model.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = read_model(path)
    return model, [str(w.message) for w in caught if issubclass(w.category, RailtrackInertKeyWarning)]


@pytest.mark.parametrize(
    ("data", "key", "why"),
    [
        ({"vehicle": {"bogie": {"primary_stiffness": 2e6}}}, "vehicle.bogie.primary_stiffness", "no vehicle"),
        ({"track": {"pad": {"model": "point", "width": 0.2}}}, "track.pad.width", "point pad has no width"),
        ({"wheel": {"contact": "hertz", "contact_stiffness": 1e9}}, "wheel.contact_stiffness", "only the linear"),
        ({"solver": {"method": "periodic", "time_step": 1e-5}}, "solver.time_step", "no time stepping"),
        ({"solver": {"integrator": "exponential", "rtol": 1e-4}}, "solver.rtol", "only LSODA"),
        ({"solver": {"method": "direct", "n_modes": 200}}, "solver.n_modes", "only the modal method"),
        ({"solver": {"periodic_samples": 128}}, "solver.periodic_samples", "only the periodic method"),
        (
            {"solver": {"method": "periodic"}, "track": {"rail": {"elements_per_bay": 8}}},
            "track.rail.elements_per_bay",
            "exact: no mesh",
        ),
    ],
)
def test_an_inert_key_in_the_file_is_warned_about_by_name(tmp_path, data, key, why):
    _, caught = _read(tmp_path, data)
    assert len(caught) == 1 and key in caught[0] and why in caught[0], caught
    assert "model.yaml" in caught[0]


def test_every_inert_key_is_named_in_one_warning(tmp_path):
    data = {"track": {"pad": {"model": "point", "width": 0.2}}, "wheel": {"contact": "hertz", "contact_stiffness": 1e9}}
    _, caught = _read(tmp_path, data)
    assert len(caught) == 1 and "track.pad.width" in caught[0] and "wheel.contact_stiffness" in caught[0]


def test_keys_that_act_give_no_warning(tmp_path):
    data = {
        "track": {"pad": {"model": "distributed", "width": 0.2}},
        "wheel": {"contact": "linear", "contact_stiffness": 1e9, "entry_bay": 6.0, "exit_bay": 32.0},
        "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 2.1}], "bogie": {"enabled": True, "primary_stiffness": 2e6}},
    }
    _, caught = _read(tmp_path, data)
    assert caught == []


def test_a_file_railtrack_wrote_warns_only_about_keys_set_away_from_their_default(tmp_path):
    """railtrack writes every key (defaults filled): the point pad's default width is not the user's doing."""
    model, _ = _read(tmp_path, {"track": {"pad": {"model": "point"}}})
    dump_model(model.to_dict(), tmp_path / "full.yaml")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read_model(tmp_path / "full.yaml")
    assert not [w for w in caught if issubclass(w.category, RailtrackInertKeyWarning)]
    changed = model.to_dict()
    changed["track"]["pad"]["width"] = 0.3
    dump_model(changed, tmp_path / "full.yaml")
    with pytest.warns(RailtrackInertKeyWarning, match=r"track\.pad\.width \(track\.pad\.model = point"):
        read_model(tmp_path / "full.yaml")


def test_railtrack_check_prints_the_warning_and_runs(tmp_path, capsys):
    from railtrack.cli import main

    path = tmp_path / "m.yaml"
    small = {
        "track": {"n_bays": 12},
        "wheel": {"entry_bay": 2, "exit_bay": 10},
        "solver": {"n_modes": 20, "start": "rest"},
    }
    small["evaluation"] = {"first_sleeper": 4, "last_sleeper": 9}
    small["vehicle"] = {"bogie": {"frame_mass": 3000.0}}
    path.write_text(yaml.safe_dump(small))
    assert main(["check", str(path)]) == 0
    err = capsys.readouterr().err
    assert "RailtrackInertKeyWarning" in err and "vehicle.bogie.frame_mass (there is no vehicle" in err, err
