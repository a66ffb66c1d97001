"""``python -m dronesearch`` is the ``dronesearch`` command."""

import sys

from dronesearch.cli import main

sys.exit(main())
