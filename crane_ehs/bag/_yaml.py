r"""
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

import functools
import re
from typing import Any

import yaml

__all__ = ['dump']

# Words of safe characters separated by single spaces; ':' only inside a word (': ' and a
# trailing ':' start a mapping in YAML); the first character must not be an indicator.
_CH = r'[A-Za-z0-9_/.+()\-]'
_WORD = rf'{_CH}+(?::{_CH}+)*'
_PLAIN = re.compile(rf'^(?=[A-Za-z0-9_/.]){_WORD}( {_WORD})*$')
_RESERVED = re.compile(
    r'^(~|null|Null|NULL|true|True|TRUE|false|False|FALSE|yes|Yes|YES|no|No|NO|on|On|ON|off|Off|'
    r'OFF|y|Y|n|N|[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|0x[0-9a-fA-F]+|0o[0-7]+|'
    r'[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))$'
)


_SHORT = {'"': '\\"', '\\': '\\\\', '\n': '\\n', '\t': '\\t', '\r': '\\r'}


def _printable(c: int) -> bool:
    # YAML's printable set, minus the characters it treats as line breaks or a BOM.
    return (0x20 <= c <= 0x7E or 0xA0 <= c <= 0xD7FF or 0xE000 <= c <= 0xFFFD
            or 0x10000 <= c <= 0x10FFFF) and c not in (0x2028, 0x2029, 0xFEFF)


@functools.lru_cache(maxsize=512)
def _double_quoted(value: str) -> str:
    # Cached: metadata.yaml is rewritten after every flushed chunk with the same long
    # custom_data strings (the run's parameters), and escaping is per character.
    out = []
    for ch in value:
        c = ord(ch)
        if ch in _SHORT:
            out.append(_SHORT[ch])
        elif _printable(c):
            out.append(ch)
        elif c < 0x100:
            out.append(f'\\x{c:02x}')
        elif c < 0x10000:
            out.append(f'\\u{c:04x}')
        else:
            out.append(f'\\U{c:08x}')
    return '"' + ''.join(out) + '"'


@functools.lru_cache(maxsize=4096)
def _plain_ok(value: str) -> bool:
    # A YAML 1.1 reader (PyYAML) resolves more plain scalars to non-strings than yaml-cpp does
    # (dates, 1_000, 1:20, ...): a value goes unquoted only if it reads back as itself.
    if not _PLAIN.match(value) or _RESERVED.match(value):
        return False
    try:
        return yaml.safe_load(value) == value
    except yaml.YAMLError:
        return False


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
        if value and _plain_ok(value):
            return value
        return _double_quoted(value)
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
