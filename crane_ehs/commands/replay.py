"""
Play a recorded bag (directory or .mcap) into the ROS graph with its original timing.

Messages are published raw on publishers of the recorded types, paced by their log time
(divided by --rate), with /clock from the log time (disable with --no-clock). --start/--end
select a window in seconds from the bag start, --topics a subset, --remap /from:=/to renames
topics, so a recorded or a real crane's sheave stream can drive ehs_node unchanged::

    crane-ehs replay out/run --rate 2 --remap /crane/joint_states:=/test/joint_states
"""

from __future__ import annotations

import argparse

__all__ = ['add_arguments', 'run']


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``crane-ehs replay``."""
    parser.add_argument('bag', help='bag directory or .mcap file')
    parser.add_argument('--rate', type=float, default=1.0, help='speed factor (default 1.0)')
    parser.add_argument('--loop', action='store_true', help='start over at the end')
    parser.add_argument('--start', type=float, default=0.0, metavar='S',
                        help='skip the first S seconds of the bag')
    parser.add_argument('--end', type=float, default=-1.0, metavar='S',
                        help='stop S seconds after the bag start (default: the end)')
    parser.add_argument('--topics', nargs='+', default=[], metavar='TOPIC',
                        help='play only these recorded topics')
    parser.add_argument('--remap', action='append', default=[], metavar='FROM:=TO',
                        help='publish recorded topic FROM on TO (repeatable)')
    parser.add_argument('--no-clock', action='store_true', help='do not publish /clock')
    parser.add_argument('--wait-for-subscribers', type=float, default=0.0, metavar='S',
                        help='wait up to S seconds until every replayed topic has a '
                        'subscriber before starting (default 0: start at once)')
    parser.add_argument('--delay', type=float, default=0.0, metavar='S',
                        help='wait S seconds (wall time) before the first message, e.g. for '
                             'subscribers to connect')


def run(args: argparse.Namespace) -> int:
    """Play the bag until it ends (or forever with --loop; Ctrl-C stops)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.parameter import Parameter

    from crane_ehs.nodes.replay import ReplayNode, spin_until_done

    params = [
        Parameter('bag', value=str(args.bag)),
        Parameter('rate', value=float(args.rate)),
        Parameter('loop', value=bool(args.loop)),
        Parameter('start_s', value=float(args.start)),
        Parameter('end_s', value=float(args.end)),
        Parameter('publish_clock', value=not args.no_clock),
        Parameter('delay_s', value=float(args.delay)),
        Parameter('wait_for_subscribers_s', value=float(args.wait_for_subscribers)),
    ]
    if args.topics:
        params.append(Parameter('topics', value=list(args.topics)))
    if args.remap:
        params.append(Parameter('remap', value=list(args.remap)))
    rclpy.init()
    node = None
    try:
        node = ReplayNode(parameter_overrides=params)
        spin_until_done(node)
        print(f'replayed {node.published} messages from {args.bag}')
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
