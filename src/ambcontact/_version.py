"""The package version, in one place (read by the files it writes and by ``--version``)."""

__version__ = "0.1.0"
