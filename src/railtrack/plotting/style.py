"""What every railtrack figure shares: the non-interactive backend, response labels, saving a PNG."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from railtrack.model.responses import RESPONSES  # noqa: E402


def label(name: str) -> str:
    """Matplotlib label of response ``name`` (from the response registry); other names unchanged."""
    return RESPONSES[name].label if name in RESPONSES else name


def save(fig, path, dpi: int = 110) -> None:
    """Lay out ``fig``, write it to exactly ``path`` as PNG, atomically, and close it.

    The format is given, so matplotlib never appends ``.png`` to a name without a suffix (``-o DIR``
    would otherwise write ``DIR.png`` beside a directory)."""
    from railtrack.io.atomic import atomic_path

    try:
        fig.tight_layout()
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, format="png")
    finally:
        plt.close(fig)
