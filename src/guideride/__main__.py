"""``python -m guideride``: the same as the ``guideride`` command."""

import sys

from .cli import main

sys.exit(main())
