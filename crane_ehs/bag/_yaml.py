"""
A small YAML emitter that lays documents out the way yaml-cpp (and so rosbag2) does.

rosbag2 writes ``metadata.yaml`` and the ``offered_qos_profiles`` channel metadata with
yaml-cpp's block style: two-space indentation, sequences indented under their key
(``key:\\n  - item``), ``~`` for null, ``""`` for the empty string, ``[]``/``{}`` for empty
collections. PyYAML's dumper lays sequences out differently, so the bag files are emitted here to
look like those ``ros2 bag record`` produces; any YAML parser reads them back identically.

Only the value types rosbag2 metadata uses are supported: dict (insertion-ordered), list, str,
int, bool and None.
"""

from __future__ import annotations

import json
import re
from typing import Any

__all__ = ['dump']

_PLAIN = re.compile(r'^[A-Za-z0-9_/.][A-Za-z0-9_/.:+\-]*( [A-Za-z0-9_/.:+\-()]+)*$')
_RESERVED = re.compile(
    r'^(~|null|Null|NULL|true|True|TRUE|false|False|FALSE|yes|Yes|YES|no|No|NO|on|On|ON|off|Off|'
    r'OFF|y|Y|n|N|[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|0x[0-9a-fA-F]+|0o[0-7]+|'
    r'[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))$'
)


def _scalar(value: Any) -> str:
    if value is None:
        return '~'
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        if value and _PLAIN.match(value) and not _RESERVED.match(value):
            return value
        # JSON string escapes are a subset of YAML double-quoted escapes.
        return json.dumps(value, ensure_ascii=False)
    msg = f'cannot emit {type(value).__name__} {value!r} as YAML'
    raise TypeError(msg)


def _is_block(value: Any) -> bool:
    return isinstance(value, (dict, list)) and len(value) > 0


def _emit(value: Any, indent: int, out: list[str]) -> None:
    pad = ' ' * indent
    if isinstance(value, dict):
        for key, item in value.items():
            if _is_block(item):
                out.append(f'{pad}{_scalar(str(key))}:')
                _emit(item, indent + 2, out)
            else:
                out.append(f'{pad}{_scalar(str(key))}: {_inline(item)}')
    elif isinstance(value, list):
        for item in value:
            if _is_block(item):
                sub: list[str] = []
                _emit(item, indent + 2, sub)
                # The first line of the item shares its line with the dash.
                sub[0] = f'{pad}- ' + sub[0][indent + 2:]
                out.extend(sub)
            else:
                out.append(f'{pad}- {_inline(item)}')
    else:
        out.append(pad + _scalar(value))


def _inline(value: Any) -> str:
    if isinstance(value, dict):
        return '{}'
    if isinstance(value, list):
        return '[]'
    return _scalar(value)


def dump(document: Any) -> str:
    """
    Emit ``document`` as block-style YAML in yaml-cpp's layout.

    Parameters
    ----------
    document : dict, list or scalar
        The document; dicts keep their insertion order.

    Returns
    -------
    str
        YAML text without a trailing newline (like ``YAML::Dump``).
    """
    if not _is_block(document):
        return _inline(document)
    out: list[str] = []
    _emit(document, 0, out)
    return '\n'.join(out)
