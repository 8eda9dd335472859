"""``python -m eigrot.io``: the ``eigrot`` command (see ``eigrot --help``)."""

import sys

from ._cli import main

if __name__ == "__main__":  # guarded: worker processes (spawn) re-import this module
    sys.exit(main())
