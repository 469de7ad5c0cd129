"""``python -m offhighway`` is the ``offhighway`` command."""

import sys

from .cli import main

sys.exit(main())
