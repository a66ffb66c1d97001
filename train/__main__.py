"""``python -m train`` is ``dronesearch train``."""

import sys

from dronesearch.cli import run_command

sys.exit(run_command("train.cli", sys.argv[1:], prog="python -m train"))
