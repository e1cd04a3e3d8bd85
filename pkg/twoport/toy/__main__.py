"""``python -m twoport.toy``: open the toy's window (:func:`twoport.toy.replay.main`).

Without pymunk or pygame it prints one line naming the extra (``pip install
'twoport[toy]'``) and exits 2, as ``python -m twoport`` does for its commands.
"""

import sys

from .._optional import MissingExtra


def _main() -> int:
    try:
        from .replay import main

        return main()
    except MissingExtra as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover - interactive
    sys.exit(_main())
