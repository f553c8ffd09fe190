"""``python -m coxswain.ros``: see :mod:`coxswain.ros.cli`."""

import sys

from .cli import main

sys.exit(main())
