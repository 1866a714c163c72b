"""``python -m fivehand``: the command-line interface (:func:`fivehand.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
