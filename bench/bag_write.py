"""
Benchmark: sustained write rate of :class:`crane_ehs.bag.BagWriter` on one core.

Writes pre-serialized Float64 and JointState messages (the bulk of a crane_ehs recording)
through ``BagWriter.write`` into a compressed bag, with sim-time log stamps 1 ms apart, and
prints messages/s and MB/s of message payload, for zstd and lz4, and the raw read-back
rate. The target is >= 50 000 small
messages/s so that recording never limits the graph.

Run: ``python bench/bag_write.py [--messages N]``.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import tempfile
import time


def _payloads() -> list[tuple[str, bytes]]:
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    joints = JointState(name=['motor', 'drum', 'girder', 'load', 'bottom_block',
                              'bottom_block_sheave'],
                        position=[0.1] * 6, velocity=[0.2] * 6, effort=[0.3] * 6)
    return [('/crane/ehs/voltage', serialize_message(Float64(data=1.25))),
            ('/crane/ehs/power', serialize_message(Float64(data=2e-5))),
            ('/crane/ehs/energy', serialize_message(Float64(data=3e-3))),
            ('/crane/joint_states', serialize_message(joints))]


def run(n: int, compression: str, root: Path) -> tuple[float, float, int]:
    """Write ``n`` messages; return (messages/s, payload MB/s, file bytes)."""
    from crane_ehs.bag import BagWriter

    payloads = _payloads()
    w = BagWriter(root / f'bench_{compression}', compression=compression)
    w.add_topic('/crane/ehs/voltage', 'std_msgs/msg/Float64')
    w.add_topic('/crane/ehs/power', 'std_msgs/msg/Float64')
    w.add_topic('/crane/ehs/energy', 'std_msgs/msg/Float64')
    w.add_topic('/crane/joint_states', 'sensor_msgs/msg/JointState')
    k = len(payloads)
    nbytes = 0
    t0 = time.perf_counter()
    for i in range(n):
        topic, data = payloads[i % k]
        w.write(topic, data, 1_000_000_000 + (i // k) * 1_000_000)
        nbytes += len(data)
    w.close()
    dt = time.perf_counter() - t0
    return n / dt, nbytes / dt / 1e6, w.file_path.stat().st_size


def read_rate(bag_dir: Path) -> float:
    """Messages/s reading the bag back as raw bytes with BagReader."""
    from crane_ehs.bag import BagReader

    t0 = time.perf_counter()
    with BagReader(bag_dir) as r:
        n = sum(1 for _ in r.messages(raw=True))
    return n / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--messages', type=int, default=300_000)
    args = parser.parse_args()
    load = os.getloadavg()
    print(f'bag_write: {args.messages} messages (3 x Float64 + 1 x JointState per ms of '
          f'log time), load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}')
    with tempfile.TemporaryDirectory() as tmp:
        for comp in ('zstd', 'lz4'):
            rate, mbps, size = run(args.messages, comp, Path(tmp))
            verdict = 'OK' if rate >= 50_000 else 'BELOW TARGET'
            back = read_rate(Path(tmp) / f'bench_{comp}')
            print(f'  {comp:5s}: write {rate:8.0f} messages/s  {mbps:6.2f} MB/s payload  '
                  f'file {size / 1e6:6.2f} MB  (target 50000 messages/s: {verdict}); '
                  f'read back raw {back:8.0f} messages/s')


if __name__ == '__main__':
    main()
