"""``python -m wmm.cli``."""

from wmm.cli import entry_point

entry_point()
