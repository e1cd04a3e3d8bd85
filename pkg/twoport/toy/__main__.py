"""``python -m twoport.toy``: open the toy's window (:func:`twoport.toy.replay.main`)."""

import sys

from .replay import main

if __name__ == "__main__":  # pragma: no cover - interactive
    sys.exit(main())
