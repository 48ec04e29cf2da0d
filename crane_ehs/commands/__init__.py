"""Implementations of the ``crane-ehs`` sub-commands (see :mod:`crane_ehs.cli`)."""

from __future__ import annotations

from pathlib import Path
import shutil

__all__ = ['prepare_output']


def prepare_output(out_dir: str | Path, bag_name: str, *, overwrite: bool) -> Path:
    """
    Create ``out_dir`` and return ``out_dir/bag_name``, the bag a command is about to write.

    An existing bag there is replaced only with ``overwrite``; otherwise a ``ValueError`` says
    how to proceed (a recording is never silently lost).
    """
    out = Path(out_dir)
    bag = out / bag_name
    if bag.exists():
        if not overwrite:
            msg = f'{bag} exists; pass --overwrite to replace it or choose another --out'
            raise ValueError(msg)
        shutil.rmtree(bag)
    out.mkdir(parents=True, exist_ok=True)
    return bag
