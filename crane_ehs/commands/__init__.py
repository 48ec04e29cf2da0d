"""Implementations of the ``crane-ehs`` sub-commands (see :mod:`crane_ehs.cli`)."""
