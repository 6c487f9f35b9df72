"""Files a model refers to, read strictly when the model is parsed (the measured rail profile).

:func:`read_text_file` is the one strict text reader of the package (model and config YAML
files, profile CSVs): a regular, readable UTF-8 file of bounded size, every failure a
:class:`~railtrack.errors.ModelError` naming the key or file, never echoing its content.
"""

from __future__ import annotations

import stat
from pathlib import Path

from railtrack.errors import ModelError


def read_text_file(path, label: str, max_bytes: int, kind: str) -> str:
    """The text of a regular, readable UTF-8 file of at most ``max_bytes``; every failure a
    :class:`ModelError` naming ``label`` (never the file's content)."""
    path = Path(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        raise ModelError(f"{label} does not exist") from None
    except OSError as exc:
        raise ModelError(f"{label} cannot be read: {exc.strerror}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ModelError(f"{label} is a directory, not a {kind}")
    if not stat.S_ISREG(st.st_mode):
        raise ModelError(f"{label} is not a regular file (a device, pipe or socket)")
    if st.st_size > max_bytes:
        raise ModelError(f"{label} has {st.st_size} bytes, more than the {max_bytes} a {kind} may have")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ModelError(f"{label} cannot be read: {exc.strerror}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelError(f"{label} is not a UTF-8 text file (binary?)") from None


#: largest profile CSV read [bytes] (a 100 km profile at 1 mm spacing is ~2 GB: resample it first)
MAX_PROFILE_BYTES = 200_000_000


def load_profile(path):
    """A measured profile: CSV with columns x [m], dip [m] (downwards positive), increasing x.

    Every value must be a finite number. Messages name the file and the line, never its
    content (an arbitrary file given by mistake is not echoed into the log).
    """
    import numpy as np  # here, not at the top: importing the model package stays free of numpy

    label = f"irregularity.file {str(path)!r}"
    text = read_text_file(path, label, MAX_PROFILE_BYTES, "CSV profile")
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        cells = line.split(",")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise ModelError(
                f"{label} line {number}: expected two numbers x [m], dip [m] separated by a comma"
            ) from None
        if len(values) != 2:
            raise ModelError(f"{label} line {number}: expected two columns x [m], dip [m], got {len(values)}")
        if not all(np.isfinite(values)):
            raise ModelError(f"{label} line {number}: x and dip must be finite numbers, got NaN or inf")
        rows.append(values)
    data = np.array(rows, dtype=float).reshape(-1, 2)
    if len(data) < 2 or np.any(np.diff(data[:, 0]) <= 0):
        raise ModelError(f"{label} must hold at least two rows x [m], dip [m] with strictly increasing x")
    return data
