"""ehs_node: parameters, bad-sample rejection with exact counts, outputs that are never NaN."""

import math

import numpy as np
import pytest

pytest.importorskip('rclpy')

from rclpy.serialization import serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from crane_ehs import conversions  # noqa: E402
from crane_ehs.core.ehs import harvest_trajectory  # noqa: E402
from crane_ehs.nodes._params import ConfigError  # noqa: E402
from crane_ehs.nodes.ehs_node import EhsNode  # noqa: E402
from crane_ehs.testing import make_node  # noqa: E402


def _js(t, pos, vel, name='bottom_block_sheave'):
    return conversions.joint_state(t, ['load', name], [0.0, pos], [0.0, vel], [0.0, 0.0])


@pytest.mark.parametrize('serialized', [False, True], ids=['message', 'bytes'])
def test_rejects_bad_samples_with_exact_counts(ros_context, serialized):
    # The node's subscription delivers bytes (raw); typed messages are accepted as well.
    node = make_node(EhsNode, context=ros_context, params={'max_gap_s': 0.05})
    take = node.on_joint_state
    if serialized:
        def take(m):
            node.on_joint_state(serialize_message(m))
    try:
        w = 1.5
        good = [(k * 1e-3, w * k * 1e-3, w) for k in range(1, 201)]
        for t, a, r in good[:100]:
            take(_js(t, a, r))
        bad = [
            _js(good[99][0], good[99][1], w),                  # duplicate stamp
            _js(good[50][0], good[50][1], w),                  # reordered
            _js(good[99][0] + 5e-4, math.nan, w),              # NaN angle
            _js(good[99][0] + 5e-4, 0.1, math.inf),            # inf rate
            _js(good[99][0] + 5e-4, 0.1, w, name='wrong'),     # missing joint
        ]
        for m in bad:
            take(m)
        if serialized:
            node.on_joint_state(b'\x00\x01\x00\x00 not a JointState')
        for t, a, r in good[100:]:
            take(_js(t, a, r))
        c = node.gate.counts
        assert c['accepted'] == 200 and c['resynced_after_gap'] == 0
        assert c['rejected_duplicate_stamp'] == 1
        assert c['rejected_reordered_stamp'] == 1
        assert c['rejected_nonfinite'] == 2
        assert c['rejected_missing_joint'] == 1
        assert c['rejected_malformed'] == serialized
        assert math.isfinite(node.harvester.voltage_v)
        # The bad samples changed nothing: same energy as the clean stream offline.
        t, a, r = (np.array(v) for v in zip(*good))
        ref = harvest_trajectory(t, a, r)
        assert node.harvester.energy_j == pytest.approx(ref['energy_j'][-1], rel=1e-9)
        # A gap longer than max_gap_s resyncs instead of integrating across it.
        take(_js(1.0, 1.5, w))
        assert node.gate.counts['resynced_after_gap'] == 1
        status = node._status()
        assert status['values']['rejected_nonfinite'] == 2 and status['level'] == 1
    finally:
        node.destroy_node()


def test_bad_parameter_names_parameter_value_and_range(ros_context):
    with pytest.raises(ConfigError, match=r'max_gap_s = -1.0 is out of range'):
        make_node(EhsNode, context=ros_context, params={'max_gap_s': -1.0})
    with pytest.raises(ConfigError,
                       match=r'^harvester\.r_z_ohm = -5\.0 is out of range; '
                       r'allowed: \(0, inf\) ohm'):
        make_node(EhsNode, context=ros_context, params={'harvester.r_z_ohm': -5.0})


def test_graph_publishes_one_output_per_accepted_sample(graph):
    node = graph.add(EhsNode)
    probes = {k: graph.probe(f'/crane/ehs/{k}', Float64) for k in ('voltage', 'power', 'energy')}
    pub = graph.publisher('/crane/joint_states', JointState)
    assert graph.wait_for_subscribers(pub, 1)
    assert graph.spin_until(lambda: node._pub_e.get_subscription_count() >= 1, timeout_s=10.0)
    n = 50
    for k in range(1, n + 1):
        pub.publish(_js(k * 1e-3, 1.5 * k * 1e-3, 1.5))
    pub.publish(_js(n * 1e-3, 0.0, 1.5))  # duplicate: rejected, nothing published
    assert graph.spin_until(lambda: len(probes['energy'].messages) >= n, timeout_s=10.0)
    graph.spin_until(lambda: False, timeout_s=0.2)  # bounded: nothing more may arrive
    assert [len(p.messages) for p in probes.values()] == [n, n, n]
    e = [m.data for m in probes['energy'].messages]
    assert all(math.isfinite(v) for v in e) and all(b >= a for a, b in zip(e, e[1:]))
    assert node.gate.counts['rejected_duplicate_stamp'] == 1
