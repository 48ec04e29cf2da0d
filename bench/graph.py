"""
Benchmark: the in-process graph (`crane-ehs simulate`) against the bare middleware cost of the
same messages, and the offline chain.

The bare chain has the same topics, types, QoS, rates and stepping as `simulate`, with trivial
callbacks: a publisher node sends /clock and a prebuilt 9-joint JointState per sample; an
"ehs" node answers each JointState with three Float64; a "sensor" node subscribes to
joint_states and ehs/energy; a recorder subscribes raw to all five topics and keeps the bytes.
The driver publishes one sample and spins until every subscriber has it, exactly as
`GraphRun` does. The difference between the two is what the physics, conversions and the
bag writer cost.

`simulate`'s nodes exchange the 1 kHz topics serialized (raw publish, `raw=True`
subscriptions, fields read from the bytes), so they skip the Python message conversion the
typed bare chain pays on every message. The same bare chain with raw publishers and
subscriptions is measured too and printed as the floor: what the DDS transport and the
executor alone cost.

    python bench/graph.py [--sim-s 10] [--executor events|single] [--offline-s 600]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np


def bare_chain(n: int, executor: str, raw: bool = False) -> float:
    """
    Steps per second of the bare middleware chain for ``n`` samples (``raw``: messages
    published and taken as bytes).
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    from crane_ehs import conversions
    from crane_ehs.core.hoist import JOINT_NAMES
    from crane_ehs.nodes.common import coupling_qos, isolated_domain_id

    ctx = Context()
    rclpy.init(context=ctx, domain_id=isolated_domain_id())
    if executor == 'events':
        from rclpy.experimental import EventsExecutor
        ex = EventsExecutor(context=ctx)
    else:
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=ctx)
    q = coupling_qos()
    kw = {'context': ctx, 'namespace': '/crane'}
    hoist, ehs, sensor, rec = (Node(x, **kw) for x in ('hoist', 'ehs', 'sensor', 'rec'))
    pj = hoist.create_publisher(JointState, 'joint_states', q)
    pc = hoist.create_publisher(Clock, '/clock', 10)
    pubs = [ehs.create_publisher(Float64, f'ehs/{k}', q) for k in ('voltage', 'power', 'energy')]
    cnt = {'ehs': 0, 'sensor_js': 0, 'sensor_e': 0, 'rec': 0}
    one = Float64(data=1.0)
    if raw:
        from rclpy.serialization import serialize_message

        one = serialize_message(one)

    def on_js(_m):
        cnt['ehs'] += 1
        for p in pubs:
            p.publish(one)

    def bump(key):
        def cb(_m):
            cnt[key] += 1
        return cb

    ehs.create_subscription(JointState, 'joint_states', on_js, q, raw=raw)
    sensor.create_subscription(JointState, 'joint_states', bump('sensor_js'), q, raw=raw)
    sensor.create_subscription(Float64, 'ehs/energy', bump('sensor_e'), q, raw=raw)
    kept = []

    def on_raw(m):
        cnt['rec'] += 1
        kept.append(m)

    for topic, typ in (('/crane/joint_states', JointState), ('/clock', Clock),
                       ('/crane/ehs/voltage', Float64), ('/crane/ehs/power', Float64),
                       ('/crane/ehs/energy', Float64)):
        rec.create_subscription(typ, topic, on_raw, QoSProfile(depth=1000), raw=True)
    for nd in (hoist, ehs, sensor, rec):
        ex.add_node(nd)
    deadline = time.monotonic() + 20
    while (pj.get_subscription_count() < 3 or pubs[2].get_subscription_count() < 2
           or pc.get_subscription_count() < 1):
        ex.spin_once(timeout_sec=0.05)
        if time.monotonic() > deadline:
            raise RuntimeError('bare chain did not connect')
    z = np.zeros(len(JOINT_NAMES))
    js = conversions.joint_state(0.0, JOINT_NAMES, z, z, z)  # prebuilt: only stamps change
    clk = Clock()
    if raw:  # serialized up front (as simulate does per block), published as bytes
        from crane_ehs.cdr import JointStateEncoder, encode_clock

        t_ns = np.arange(1, n + 1, dtype=np.int64) * 1_000_000
        zz = np.zeros((n, len(JOINT_NAMES)))
        js_raw = JointStateEncoder(JOINT_NAMES).encode(t_ns, zz, zz, zz)
        clk_raw = encode_clock(t_ns)
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        if raw:
            pc.publish(clk_raw[k - 1])
            pj.publish(js_raw[k - 1])
        else:
            stamp = conversions.time_from_ns(k * 1_000_000)
            clk.clock = stamp
            js.header.stamp = stamp
            pc.publish(clk)
            pj.publish(js)
        want = 5 * k
        while cnt['ehs'] < k or cnt['sensor_js'] < k or cnt['sensor_e'] < k or \
                cnt['rec'] < want:
            ex.spin_once(timeout_sec=0.05)
    dt = time.perf_counter() - t0
    for nd in (hoist, ehs, sensor, rec):
        nd.destroy_node()
    ctx.try_shutdown()
    return n / dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument('--sim-s', type=float, default=10.0, help='sim seconds for the graph runs')
    ap.add_argument('--executor', choices=('events', 'single'), default='events')
    ap.add_argument('--offline-s', type=float, default=600.0,
                    help='sim seconds for the offline chain')
    ap.add_argument('--repeat', type=int, default=3, help='interleaved repeats (best taken)')
    a = ap.parse_args()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    from crane_ehs.simulation import ChainConfig, GraphRun, OfflineRun

    n = int(round(a.sim_s * 1000))
    print(f'load average before: {os.getloadavg()[0]:.2f} (2 cores)')
    cfg = ChainConfig.load(duration_s=a.sim_s)
    bare, floor, sim, rtf, dropped = [], [], [], [], 0
    # Interleaved repeats: all see the same machine state; the best of each is reported
    # (the machine is shared, so the minimum time is the least disturbed measurement).
    for _ in range(a.repeat):
        bare.append(bare_chain(n, a.executor))
        floor.append(bare_chain(n, a.executor, raw=True))
        with tempfile.TemporaryDirectory() as d:
            r = GraphRun(cfg, d, executor=a.executor).run()
        sim.append(r.samples / r.wall_s)
        rtf.append(r.real_time_factor)
        dropped += r.samples_dropped
    b, f, g = max(bare), max(floor), max(sim)

    def line(label, best, all_):
        print(f'{label:<44} best {best:8.0f} steps/s ({1e6 / best:4.0f} us/step); '
              f'all: {", ".join(f"{x:.0f}" for x in all_)}')

    line(f'bare middleware chain ({a.executor} executor)', b, bare)
    line('bare chain, serialized messages (floor)', f, floor)
    line('crane-ehs simulate (graph)', g, sim)
    print(f'simulate / bare time ratio: {b / g:.2f} (target <= 1.5); simulate / floor '
          f'{f / g:.2f}; real-time factor {max(rtf):.2f} (target >= 3); coupling samples '
          f'dropped: {dropped}')
    cfg = ChainConfig.load(duration_s=a.offline_s)
    best = None
    for _ in range(a.repeat):
        with tempfile.TemporaryDirectory() as d:
            r = OfflineRun(cfg, d).run()
        best = r if best is None or r.wall_s < best.wall_s else best
    r = best
    print(f'offline chain (best of {a.repeat}): {r.sim_duration_s:.0f} sim s in '
          f'{r.wall_s:.2f} s wall = {r.real_time_factor:.0f}x real time (target >= 100), '
          'bag at 100 Hz')
    print(f'load average after: {os.getloadavg()[0]:.2f}')


if __name__ == '__main__':
    main()
