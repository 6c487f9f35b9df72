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
    """Lay out ``fig``, write it to ``path`` (PNG) and close it."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
