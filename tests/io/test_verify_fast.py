"""The run-file check's shortcuts give the verdicts of the plain path (railtrack.io.verify).

- the model file beside a run, read by libyaml with the strict loader, is what read_yaml reads (YAML 1.2
  numbers, key order), and a file that loader refuses gets read_yaml's own message;
- compare_models with the expected model identical to the carried one parses once, yet still finds a
  difference of type or value.
"""

from __future__ import annotations

import pytest

from railtrack.errors import ModelError
from railtrack.io import verify
from railtrack.io.modelfile import dump_model, read_yaml
from railtrack.model.typed import parse_model


def test_model_file_read_by_libyaml_is_what_read_yaml_reads(tmp_path):
    path = tmp_path / "r01.yaml"
    dump_model(parse_model({"wheel": {"speed": 27.5}}).to_dict(), path)
    got, want = verify._read_model_file(path), read_yaml(path, "model file")
    assert got == want and list(got) == list(want)
    tricky = tmp_path / "tricky.yaml"
    tricky.write_text("a: 2.5e8\nb: 010\nc: 0o10\nd: yes\ne: 1:30\nf: 1e-3\ng: .inf\n")
    assert verify._read_model_file(tricky) == read_yaml(tricky, "model file")
    assert verify._read_model_file(tricky)["a"] == 2.5e8 and verify._read_model_file(tricky)["b"] == 10


@pytest.mark.parametrize("text", ["a: 1\na: 2\n", "a: [1, 2\n", "a: b: c\n", "a: \x00\n"])
def test_a_refused_model_file_gets_read_yamls_message(tmp_path, text):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises(ModelError) as plain:
        read_yaml(path, "model file")
    with pytest.raises(ModelError) as fast:
        verify._read_model_file(path)
    assert str(fast.value) == str(plain.value)


def test_compare_models_shortcut_keeps_the_differences():
    model = parse_model({}).to_dict()
    assert verify.compare_models(model, model) == []
    other = parse_model({"wheel": {"speed": 30.0}}).to_dict()
    assert any(d.startswith("wheel.speed") for d in verify.compare_models(model, other))
    assert not verify._identical({"a": 1}, {"a": 1.0}) and verify._identical({"a": [1, 2.0]}, {"a": [1, 2.0]})
    assert verify._identical({"a": 1, "b": 2}, {"b": 2, "a": 1})
