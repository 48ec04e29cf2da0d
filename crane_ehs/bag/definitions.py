"""
Message definitions and RIHS01 type hashes from the installed interface packages.

rosbag2 stores, per message type, one MCAP schema (encoding ``ros2msg``) whose text is the type's
``.msg`` file followed by every type it depends on, each introduced by a separator line of 80
``=`` and a ``MSG: pkg/Type`` header (``rosbag2_cpp::LocalMessageDefinitionSource``)::

    <text of sensor_msgs/msg/JointState.msg>
    ================================================================================
    MSG: std_msgs/Header
    <text of std_msgs/msg/Header.msg>
    ================================================================================
    MSG: builtin_interfaces/Time
    <text of builtin_interfaces/msg/Time.msg>

Dependencies are found with rosbag2's own field-type pattern, visited depth first in sorted
order and each written once. When a type has no ``.msg`` (IDL-only), the IDL texts are used with
``IDL:`` headers and encoding ``ros2idl``, as rosbag2 does.

The type hash (``RIHS01_<sha256>``) is read from the ``.json`` type description that rosidl
installs next to the ``.msg``. Package ``share/`` directories are located through the ament
index when ``AMENT_PREFIX_PATH`` is set, and otherwise under ``sys.prefix`` and next to the
installed Python package (the PyPI wheels install to ``<venv>/share``).
"""

from __future__ import annotations

import functools
import importlib.util
import json
import os
from pathlib import Path
import re
import sys

from .errors import BagError

__all__ = ['MessageDefinition', 'find_share', 'message_definition', 'split_type', 'type_hash']

SEPARATOR = '=' * 80
_MSG_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_IDL_INCLUDE = re.compile(r'(?:^|\n)#include\s+(?:"|<)([a-zA-Z0-9_/]+)\.idl(?:"|>)')
_PRIMITIVES = frozenset(
    ('bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16', 'int32',
     'uint32', 'int64', 'uint64', 'string', 'wstring')
)
_NAME = r'[a-zA-Z][a-zA-Z0-9_]*'
_TYPE_RE = re.compile(rf'^({_NAME})/(?:({_NAME})/)?({_NAME})$')


class MessageDefinition:
    """
    The schema rosbag2 stores for one message type.

    Attributes
    ----------
    msg_type : str
        ``pkg/msg/Type``.
    encoding : str
        ``'ros2msg'`` or ``'ros2idl'``.
    text : str
        The full definition with its dependencies.
    type_hash : str
        ``'RIHS01_<hex>'``, or ``''`` when the package installed no type description.
    """

    __slots__ = ('encoding', 'msg_type', 'text', 'type_hash')

    def __init__(self, msg_type: str, encoding: str, text: str, type_hash: str) -> None:
        self.msg_type = msg_type
        self.encoding = encoding
        self.text = text
        self.type_hash = type_hash


def split_type(msg_type: str) -> tuple[str, str, str]:
    """
    Split ``pkg/msg/Type`` (or ``pkg/Type``) into ``(pkg, 'msg', 'Type')``.

    Raises
    ------
    ValueError
        If the name is not a ROS 2 interface type name.
    """
    m = _TYPE_RE.match(msg_type)
    if not m:
        msg = f"msg_type {msg_type!r} is not an interface type name like 'std_msgs/msg/Float64'"
        raise ValueError(msg)
    return m.group(1), m.group(2) or 'msg', m.group(3)


def _candidate_prefixes() -> list[Path]:
    prefixes: list[Path] = []
    for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if p:
            prefixes.append(Path(p))
    prefixes.append(Path(sys.prefix))
    return prefixes


@functools.cache
def find_share(package: str) -> Path:
    """
    Locate ``share/<package>`` of an installed interface package.

    Parameters
    ----------
    package : str
        Package name, e.g. ``'sensor_msgs'``.

    Returns
    -------
    pathlib.Path
        The package's share directory.

    Raises
    ------
    BagError
        If no installation of the package is found.
    """
    if os.environ.get('AMENT_PREFIX_PATH'):
        try:
            from ament_index_python.packages import get_package_share_directory

            return Path(get_package_share_directory(package))
        except Exception:  # noqa: BLE001, S110 - fall through to the prefix search
            pass
    for prefix in _candidate_prefixes():
        share = prefix / 'share' / package
        if share.is_dir():
            return share
    # A Python package installed elsewhere (e.g. a --user or --target install): walk up from it.
    spec = importlib.util.find_spec(package)
    if spec is not None and spec.origin:
        for parent in Path(spec.origin).resolve().parents:
            share = parent / 'share' / package
            if share.is_dir():
                return share
    msg = (f'{package}: interface package not found (looked in AMENT_PREFIX_PATH, '
           f'{sys.prefix}/share and next to the Python package)')
    raise BagError(msg)


def _read(package: str, sub: str, name: str, ext: str) -> str | None:
    path = find_share(package) / sub / f'{name}{ext}'
    try:
        return path.read_text(encoding='utf-8')
    except FileNotFoundError:
        return None


def _msg_dependencies(text: str, package: str) -> list[str]:
    deps = set()
    for m in _MSG_FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in _PRIMITIVES:
            continue
        deps.add(t if '/' in t else f'{package}/{t}')
    return sorted(deps)


def _full_text(root: str, ext: str) -> str:
    seen: set[str] = set()
    header = 'MSG: ' if ext == '.msg' else 'IDL: '

    def visit(type_name: str, depth: int) -> str:
        if depth <= 0:
            msg = f'{root}: message definition nests too deeply'
            raise BagError(msg)
        pkg, sub, name = split_type(type_name)
        text = _read(pkg, sub, name, ext)
        if text is None:
            raise FileNotFoundError(type_name)
        if ext == '.msg':
            deps = _msg_dependencies(text, pkg)
        else:
            deps = sorted(set(_IDL_INCLUDE.findall(text)))
        out = text
        for dep in deps:
            if dep not in seen:
                seen.add(dep)
                out += '\n' + SEPARATOR + '\n' + header + dep + '\n' + visit(dep, depth - 1)
        return out

    result = visit(root, 50)
    if ext == '.idl':
        result = SEPARATOR + '\n' + header + root + '\n' + result
    return result


def type_hash(msg_type: str) -> str:
    """
    The RIHS01 hash of a type from its installed ``.json`` type description ('' if none).

    Parameters
    ----------
    msg_type : str
        ``pkg/msg/Type``.
    """
    pkg, sub, name = split_type(msg_type)
    text = _read(pkg, sub, name, '.json')
    if text is None:
        return ''
    full = f'{pkg}/{sub}/{name}'
    for entry in json.loads(text).get('type_hashes', []):
        if entry.get('type_name') == full:
            return str(entry.get('hash_string', ''))
    return ''


@functools.cache
def message_definition(msg_type: str) -> MessageDefinition:
    """
    The schema text, encoding and type hash rosbag2 would store for ``msg_type``.

    Parameters
    ----------
    msg_type : str
        ``pkg/msg/Type``, e.g. ``'sensor_msgs/msg/JointState'``.

    Returns
    -------
    MessageDefinition

    Raises
    ------
    BagError
        If neither a ``.msg`` nor an ``.idl`` definition is installed for the type.
    """
    pkg, sub, name = split_type(msg_type)
    canonical = f'{pkg}/{sub}/{name}'
    try:
        text = _full_text(canonical, '.msg')
        encoding = 'ros2msg'
    except FileNotFoundError:
        try:
            text = _full_text(canonical, '.idl')
            encoding = 'ros2idl'
        except FileNotFoundError as exc:
            msg = f'{canonical}: no .msg or .idl definition installed for {exc.args[0]}'
            raise BagError(msg) from None
    return MessageDefinition(canonical, encoding, text, type_hash(canonical))
