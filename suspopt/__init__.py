"""suspopt — optimisation-driven suspension design."""

__version__ = "0.1.0"
