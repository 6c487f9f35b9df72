"""``python -m railtrack``: the same command line as ``railtrack``."""

import sys

from .cli import main

sys.exit(main())
