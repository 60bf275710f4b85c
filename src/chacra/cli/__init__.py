"""The ``chacra`` command line."""
