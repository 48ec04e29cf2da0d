"""
Tier 2: how the in-process graph accounts for its messages -- every recorded message at the
sim time of the sample that caused it, per-topic counts equal to what the nodes published, the
hoist's per-block stamp conversion equal to the per-sample one, and the give-up path after a
recorder timeout.
"""

import numpy as np
import pytest

pytest.importorskip('rclpy')

from rclpy.serialization import deserialize_message  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from crane_ehs import conversions  # noqa: E402
from crane_ehs.bag import BagReader  # noqa: E402
from crane_ehs.core.hoist import JOINT_NAMES, HoistSimulator  # noqa: E402
from crane_ehs.nodes import hoist_node as hn  # noqa: E402
from crane_ehs.simulation import ChainConfig, GraphRun, _published  # noqa: E402
from crane_ehs.testing import config_path, make_node  # noqa: E402


def _stamp_ns(msg):
    if hasattr(msg, 'header'):
        s = msg.header.stamp
    elif hasattr(msg, 'clock'):
        s = msg.clock
    else:
        return None
    return s.sec * 10**9 + s.nanosec


def test_every_recorded_message_is_logged_at_its_own_stamp(tmp_path):
    # 2.5 s: batteries at 0, 1, 2 s and diagnostics from all three nodes, which the sensor
    # publishes in its joint-state callback -- after ehs/energy of the same sample.
    cfg = ChainConfig.load(duration_s=2.5)
    run = GraphRun(cfg, tmp_path / 'g').run()
    assert run.samples == 2500 and run.samples_dropped == 0
    with BagReader(tmp_path / 'g' / 'bag') as r:
        counts = {t: i.message_count for t, i in r.topics.items()}
        stamped = 0
        for topic, log_ns, msg in r.messages():
            want = _stamp_ns(msg)
            if want is not None:
                assert log_ns == want, topic
                stamped += 1
    assert counts['/crane/sensor_node/battery'] == 3
    assert counts['/diagnostics'] >= 3
    assert stamped == sum(counts[t] for t in counts if not t.startswith('/crane/ehs/'))
    for k in ('voltage', 'power', 'energy'):
        assert counts[f'/crane/ehs/{k}'] == run.samples


class _Stub:
    def __init__(self):
        self.sent = []

    def publish(self, msg):
        # The hoist publishes serialized messages: read them back as a subscriber would.
        typ = JointState if len(msg) > 12 else Clock
        msg = deserialize_message(msg, typ)
        self.sent.append((_stamp_ns(msg), list(getattr(msg, 'position', []))))


def test_hoist_block_conversion_equals_per_sample_conversion(ros_context):
    node = make_node(hn.HoistNode, context=ros_context, params_file=config_path(), driven=True,
                     params={'real_time_factor': 0.0, 'duration_s': 0.2, 'block_size': 7})
    try:
        node._pub_js, node._pub_clock = _Stub(), _Stub()
        assert node.step(1000) == 200 and node.done and not node.publish_next()
        js, clock = node._pub_js.sent, node._pub_clock.sent
    finally:
        node.destroy_node()
    # The same model advanced independently in the same blocks, converted sample by sample.
    sim = HoistSimulator(node.model_params, node.scenario)
    want = []
    while len(want) < 200:
        s = sim.advance(min(7, 200 - len(want)), 1e-3)
        for i in range(len(s.t_s)):
            m = conversions.joint_state(float(s.t_s[i]), JOINT_NAMES, s.joint_position[i],
                                        s.joint_velocity[i], s.joint_effort[i])
            want.append((_stamp_ns(m), list(m.position)))
    assert js == want
    assert [t for t, _ in clock] == [t for t, _ in want]
    assert np.all(np.diff([t for t, _ in js]) == 1_000_000)


class _Counter:
    published = 0


class _Node:
    def __init__(self, **kw):
        self._diag = _Counter()
        self.__dict__.update(kw)


class _Writer:
    def __init__(self, counts):
        self.counts = counts

    def count(self, topic):
        return self.counts.get(topic, 0)


def test_give_up_counts_the_shortfall_once_and_warns():
    hoist = _Node(published=10, clock_published=10, t_s=0.01)
    ehs = _Node(published=10)
    sensor = _Node(battery_published=1, measurements_published=0)
    want = _published(hoist, ehs, sensor)
    have = dict(want, **{'/clock': 8, '/crane/sensor_node/battery': 0})
    lost = dict.fromkeys(want, 0)
    g = GraphRun(ChainConfig.load(duration_s=1.0), '/nonexistent', timeout_s=0.5)
    with pytest.warns(RuntimeWarning, match='/clock'):
        assert g._give_up(_Writer(have), lost, hoist, ehs, sensor) == 3
    assert lost['/clock'] == 2 and lost['/crane/sensor_node/battery'] == 1
    assert sum(lost.values()) == 3
    # Already counted: a second timeout without new messages adds nothing.
    assert g._give_up(_Writer(have), lost, hoist, ehs, sensor) == 0
