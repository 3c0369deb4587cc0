"""``python -m hsrdyna.cli``: the same as the ``hsrdyna`` command."""

from __future__ import annotations

import sys

from hsrdyna.cli import main

sys.exit(main())
