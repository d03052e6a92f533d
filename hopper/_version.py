"""The package's version, its one source: pyproject.toml reads it (`[tool.setuptools.dynamic]`), and results carry
it as `version`. A constant rather than importlib.metadata, whose import costs every command tens of milliseconds."""

__version__ = "0.1.0"
