"""The package's version (one place: the package, the command line and the experiments' records read it)."""

__version__ = "0.2.0"
