"""``python -m twoport.toy``: open the toy's window (:func:`twoport.toy.window.main`)."""

import sys

from .window import main

if __name__ == "__main__":  # pragma: no cover - interactive
    sys.exit(main())
