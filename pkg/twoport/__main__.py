"""``python -m twoport``: see :mod:`twoport.cli`."""

import sys

from .cli import main

sys.exit(main())
