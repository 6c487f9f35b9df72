"""``python -m railtrack``: the same command line as ``railtrack``."""

import sys

from railtrack.cli import main

sys.exit(main())
