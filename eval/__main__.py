"""``python -m eval`` is ``dronesearch eval``."""

import sys

from dronesearch.cli import run_command

sys.exit(run_command("eval.cli", sys.argv[1:], prog="python -m eval"))
