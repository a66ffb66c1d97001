"""``python -m dronesearch`` is the ``dronesearch`` command."""

import sys

from dronesearch.cli.main import main

sys.exit(main())
