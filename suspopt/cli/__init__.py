"""The command line: ``suspopt`` and its subcommands (the core knows nothing of it)."""
