"""``python -m eigrot.io``: the ``eigrot`` command (see ``eigrot --help``)."""

import sys

from ._cli import main

sys.exit(main())
