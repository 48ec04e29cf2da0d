"""
Show what a bag holds: files, duration, topics with types and counts, custom_data.

Like ``ros2 bag info``; works on bag directories and bare .mcap files, and on interrupted
recordings (it says how much was recoverable; --recover OUT rewrites them as a finished bag)::

    crane-ehs bag-info out/run
    crane-ehs bag-info crashed_run --recover crashed_run_fixed
"""

from __future__ import annotations

import argparse
import datetime
import json
import sys
import warnings

__all__ = ['add_arguments', 'format_info', 'run']


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``crane-ehs bag-info``."""
    parser.add_argument('bag', help='bag directory or .mcap file')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    parser.add_argument('--recover', metavar='OUT', default=None,
                        help='also copy the readable messages into a new, finished bag OUT '
                             '(for interrupted recordings other tools refuse)')


def _size(n: float) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{int(n)} B'
        n /= 1024
    return f'{n:.1f} GiB'


def _stamp(ns: int | None) -> str:
    if ns is None:
        return '-'
    when = datetime.datetime.fromtimestamp(ns / 1e9, tz=datetime.UTC)
    return f'{when:%b %d %Y %H:%M:%S}.{ns % 10**9:09d} ({ns // 10**9}.{ns % 10**9:09d})'


def summary(reader) -> dict:
    """The bag's summary as a plain dict (what ``--json`` prints)."""
    return {
        'path': str(reader.path),
        'files': [str(f.name) for f in reader.files],
        'bag_size_bytes': sum(f.stat().st_size for f in reader.files),
        'storage_id': 'mcap',
        'ros_distro': reader.ros_distro,
        'duration_ns': reader.duration_ns,
        'start_ns': reader.start_ns,
        'end_ns': reader.end_ns,
        'message_count': reader.message_count,
        'truncated': reader.truncated,
        'topics': [
            {'name': t.name, 'type': t.msg_type, 'count': t.message_count,
             'serialization_format': t.serialization_format, 'type_hash': t.type_hash}
            for t in reader.topics.values()
        ],
        'custom_data': dict(reader.custom_data),
    }


def format_info(info: dict) -> str:
    """Render :func:`summary` in ``ros2 bag info``'s layout."""
    pad = ' ' * 19
    lines = [
        f'{"Files:":<19}' + f'\n{pad}'.join(info['files']),
        f'{"Bag size:":<19}{_size(info["bag_size_bytes"])}',
        f'{"Storage id:":<19}{info["storage_id"]}',
        f'{"ROS Distro:":<19}{info["ros_distro"] or "unknown"}',
        f'{"Duration:":<19}{info["duration_ns"] / 1e9:.9f}s',
        f'{"Start:":<19}{_stamp(info["start_ns"])}',
        f'{"End:":<19}{_stamp(info["end_ns"])}',
        f'{"Messages:":<19}{info["message_count"]}',
    ]
    if info['truncated']:
        lines.append(f'{"Recording:":<19}INTERRUPTED: unfinished file, the complete chunks '
                     'are listed (the last chunk was lost)')
    width = max((len(t['name']) for t in info['topics']), default=0)
    tw = max((len(t['type']) for t in info['topics']), default=0)
    topic_lines = [
        f'Topic: {t["name"]:<{width}} | Type: {t["type"]:<{tw}} | Count: {t["count"]} | '
        f'Serialization Format: {t["serialization_format"]}'
        for t in info['topics']
    ]
    lines.append(f'{"Topic information:":<19}' + f'\n{pad}'.join(topic_lines))
    custom = [f'{k}: {v}' for k, v in sorted(info['custom_data'].items())]
    lines.append(f'{"Custom data:":<19}' + f'\n{pad}'.join(custom))
    return '\n'.join(lines)


def run(args: argparse.Namespace) -> int:
    """Print the summary; a broken bag is a one-line error (exit status 2)."""
    from crane_ehs.bag import BagReader, BagWarning

    with warnings.catch_warnings():
        warnings.simplefilter('ignore', BagWarning)  # reported in the summary instead
        reader = BagReader(args.bag)
    try:
        info = summary(reader)
    finally:
        reader.close()
    if args.json:
        json.dump(info, sys.stdout, indent=2)
        sys.stdout.write('\n')
    else:
        print(format_info(info))
    if args.recover:
        from crane_ehs.bag import recover

        n = recover(args.bag, args.recover)
        print(f'recovered {n} messages into {args.recover}', file=sys.stderr)
    return 0
