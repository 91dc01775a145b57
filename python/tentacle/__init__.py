"""tentacle: simulate tentacle arms (continuum robot arms) and control their shape (docs/python.md)."""
from ._tentacle import __version__  # noqa: F401
