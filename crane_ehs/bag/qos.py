"""
QoS profiles as rosbag2 stores them (metadata version 9, ROS 2 Jazzy).

rosbag2 keeps each topic's ``offered_qos_profiles`` -- the QoS of the publishers it recorded --
so that ``ros2 bag play`` can offer the same. In metadata version 9 a profile is a mapping with
the policies spelled as rmw's lower-case strings and durations as ``{sec, nsec}``::

    - history: keep_last
      depth: 10
      reliability: reliable
      durability: volatile
      deadline:
        sec: 9223372036
        nsec: 854775807
      lifespan: {sec: ..., nsec: ...}
      liveliness: automatic
      liveliness_lease_duration: {sec: ..., nsec: ...}
      avoid_ros_namespace_conventions: false

``metadata.yaml`` holds that list as a YAML sequence; the MCAP channel metadata entry
``offered_qos_profiles`` holds the same list serialized to a YAML string (rosbag2's
``serialize_rclcpp_qos_vector``). This module converts between those dicts, rclpy
``QoSProfile`` objects (duck-typed: no rclpy import here) and the YAML string.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import yaml

from . import _yaml

__all__ = [
    'DURATION_INFINITE_NS',
    'default_profile',
    'normalize_profiles',
    'profile_from_qos',
    'profiles_from_yaml',
    'profiles_to_yaml',
]

#: RMW_DURATION_INFINITE: INT64_MAX nanoseconds, stored as {sec: 9223372036, nsec: 854775807}.
DURATION_INFINITE_NS = 2**63 - 1

# rmw_qos_*_policy_to_str spellings (rmw/qos_string_conversions.c), indexed by the enum value
# rclpy uses (rclpy.qos.*Policy).
_HISTORY = {0: 'system_default', 1: 'keep_last', 2: 'keep_all', 3: 'unknown'}
_RELIABILITY = {0: 'system_default', 1: 'reliable', 2: 'best_effort', 3: 'unknown',
                4: 'best_available'}
_DURABILITY = {0: 'system_default', 1: 'transient_local', 2: 'volatile', 3: 'unknown',
               4: 'best_available'}
_LIVELINESS = {0: 'system_default', 1: 'automatic', 3: 'manual_by_topic', 4: 'unknown',
               5: 'best_available'}
_POLICIES = {
    'history': _HISTORY,
    'reliability': _RELIABILITY,
    'durability': _DURABILITY,
    'liveliness': _LIVELINESS,
}
_DURATIONS = ('deadline', 'lifespan', 'liveliness_lease_duration')


def _duration(ns: int) -> dict[str, int]:
    return {'sec': int(ns) // 1_000_000_000, 'nsec': int(ns) % 1_000_000_000}


def default_profile(
    *, depth: int = 10, reliability: str = 'reliable', durability: str = 'volatile'
) -> dict[str, Any]:
    """
    A keep-last profile with unspecified (infinite) deadline, lifespan and lease.

    Parameters
    ----------
    depth : int
        History depth.
    reliability, durability : str
        rmw policy strings, e.g. ``'reliable'``/``'best_effort'``, ``'volatile'``/
        ``'transient_local'``.

    Returns
    -------
    dict
        One profile in rosbag2's version-9 layout.
    """
    return {
        'history': 'keep_last',
        'depth': int(depth),
        'reliability': reliability,
        'durability': durability,
        'deadline': _duration(DURATION_INFINITE_NS),
        'lifespan': _duration(DURATION_INFINITE_NS),
        'liveliness': 'automatic',
        'liveliness_lease_duration': _duration(DURATION_INFINITE_NS),
        'avoid_ros_namespace_conventions': False,
    }


def _policy_name(kind: str, value: Any) -> str:
    table = _POLICIES[kind]
    if isinstance(value, str):
        name = value.lower()
        if name not in table.values():
            msg = f'QoS {kind} {value!r} is not one of {sorted(table.values())}'
            raise ValueError(msg)
        return name
    raw = getattr(value, 'value', value)
    try:
        return table[int(raw)]
    except (KeyError, TypeError, ValueError):
        msg = f'QoS {kind} {value!r} is not one of {sorted(table)}'
        raise ValueError(msg) from None


def _duration_ns(value: Any) -> int:
    if isinstance(value, Mapping):
        return int(value['sec']) * 1_000_000_000 + int(value['nsec'])
    if hasattr(value, 'nanoseconds'):  # rclpy.duration.Duration
        return int(value.nanoseconds)
    return int(value)


def profile_from_qos(qos: Any) -> dict[str, Any]:
    """
    Convert an rclpy ``QoSProfile`` (or a profile dict) to rosbag2's version-9 layout.

    Parameters
    ----------
    qos : rclpy.qos.QoSProfile or Mapping
        Either object; policies may be enums, their integer values or rmw strings; durations
        rclpy ``Duration``, integer nanoseconds or ``{sec, nsec}``.

    Returns
    -------
    dict
        The profile with keys in rosbag2's order.
    """
    get = qos.get if isinstance(qos, Mapping) else (lambda k, d=None: getattr(qos, k, d))
    out: dict[str, Any] = {}
    out['history'] = _policy_name('history', get('history', 1))
    out['depth'] = int(get('depth', 0) or 0)
    out['reliability'] = _policy_name('reliability', get('reliability', 0))
    out['durability'] = _policy_name('durability', get('durability', 0))
    for key in _DURATIONS[:2]:
        out[key] = _duration(_duration_ns(get(key, DURATION_INFINITE_NS)))
    out['liveliness'] = _policy_name('liveliness', get('liveliness', 0))
    out['liveliness_lease_duration'] = _duration(
        _duration_ns(get('liveliness_lease_duration', DURATION_INFINITE_NS))
    )
    out['avoid_ros_namespace_conventions'] = bool(get('avoid_ros_namespace_conventions', False))
    return out


def normalize_profiles(profiles: Iterable[Any] | None) -> list[dict[str, Any]]:
    """Convert a list of QoS profiles (rclpy or dicts) to version-9 dicts; ``None`` -> ``[]``."""
    if profiles is None:
        return []
    if isinstance(profiles, (Mapping, str)) or hasattr(profiles, 'reliability'):
        profiles = [profiles]
    return [profile_from_qos(p) for p in profiles]


def profiles_to_yaml(profiles: list[dict[str, Any]]) -> str:
    """The channel-metadata string: the profile list as YAML (``[]`` when empty)."""
    return _yaml.dump(list(profiles))


def profiles_from_yaml(text: str | list | None) -> list[dict[str, Any]]:
    """
    Parse ``offered_qos_profiles`` from a channel string or a metadata.yaml list.

    Accepts version-9 strings and the integer enums of metadata version 8 and earlier.
    """
    if text is None or text == '':
        return []
    items = yaml.safe_load(text) if isinstance(text, str) else text
    if not items:
        return []
    return [profile_from_qos(item) for item in items]
