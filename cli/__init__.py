"""The command line: ``dronesearch COMMAND``, one thin module per command (the top layer)."""
