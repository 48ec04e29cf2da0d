"""
The recorder node: discovers and records graph topics with matched QoS (in-process graph), and
a real ``recorder`` process stopped by SIGINT/SIGTERM leaves a bag every reader opens.
"""

from __future__ import annotations

import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import uuid

import pytest
import yaml

rclpy = pytest.importorskip('rclpy')
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from crane_ehs.bag import BagReader
from crane_ehs.bag.definitions import type_hash
from crane_ehs.nodes._params import ConfigError
from crane_ehs.nodes.recorder import RecorderNode
from crane_ehs.testing import make_node


def _ns() -> str:
    return '/t' + uuid.uuid4().hex[:8]


def test_records_selected_topics_with_matched_qos(graph, tmp_path):
    ns = _ns()
    pub_node = graph.add_node(rclpy.node.Node('pub', context=graph.context, namespace=ns,
                                              use_global_arguments=False))
    reliable = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
    best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.VOLATILE)
    p_power = pub_node.create_publisher(Float64, 'ehs/power', reliable)
    p_joint = pub_node.create_publisher(JointState, 'joint_states', best_effort)
    p_other = pub_node.create_publisher(Float64, 'not_selected', reliable)
    rec = graph.add(RecorderNode, namespace=ns, params={
        'output': str(tmp_path / 'bag'), 'topics': [f'{ns}/ehs/power'],
        'topic_regex': f'{ns}/joint_.*', 'rescan_period_s': 0.05, 'chunk_interval_s': 0.05})
    want = {f'{ns}/ehs/power': 'std_msgs/msg/Float64',
            f'{ns}/joint_states': 'sensor_msgs/msg/JointState'}
    assert graph.spin_until(lambda: rec.recorded_topics == want and rec.ready(),
                            timeout_s=20.0)
    assert graph.wait_for_subscribers(p_power) and graph.wait_for_subscribers(p_joint)
    for i in range(20):
        p_power.publish(Float64(data=float(i)))
        p_joint.publish(JointState(name=['sheave'], position=[0.1 * i]))
        p_other.publish(Float64(data=-1.0))
    # Best-effort samples may be dropped; reliable ones may not.
    assert graph.spin_until(lambda: rec.counts.get(f'{ns}/ehs/power', 0) == 20
                            and rec.counts.get(f'{ns}/joint_states', 0) >= 1, timeout_s=20.0)
    rec.finish()
    r = BagReader(tmp_path / 'bag')
    assert set(r.topics) == set(want)
    power = [m.data for t, _, m in r.messages(f'{ns}/ehs/power')]
    assert power == [float(i) for i in range(20)]  # reliable: none lost, in order
    joints = [round(m.position[0] / 0.1) for _, _, m in r.messages(f'{ns}/joint_states')]
    assert joints == sorted(set(joints)) and set(joints) <= set(range(20))
    for topic, info in r.topics.items():
        assert info.type_hash == type_hash(want[topic])
    assert r.topics[f'{ns}/ehs/power'].qos[0]['reliability'] == 'reliable'
    assert r.topics[f'{ns}/joint_states'].qos[0]['reliability'] == 'best_effort'
    assert r.custom_data['recorder.topic_regex'] == f'{ns}/joint_.*'


def test_record_local_writes_without_the_graph(graph, tmp_path):
    rec = graph.add(RecorderNode, params={'output': str(tmp_path / 'b'), 'topics': ['/none']})
    for i in range(5):
        rec.record_local('/crane/ehs/energy', 'std_msgs/msg/Float64', Float64(data=i * 0.5),
                         log_time_ns=10**9 + i)
    rec.finish()
    r = BagReader(tmp_path / 'b')
    assert [(ns, m.data) for _, ns, m in r.messages()] == [(10**9 + i, i * 0.5)
                                                          for i in range(5)]


@pytest.mark.parametrize('params, needle', [
    ({'compression': 'gzip'}, 'compression'),
    ({'chunk_interval_s': 0.0}, 'chunk_interval_s'),
    ({'topic_regex': '(unclosed'}, 'topic_regex'),
])
def test_bad_parameters_fail_construction_naming_them(graph, tmp_path, params, needle):
    params = {'output': str(tmp_path / 'b'), **params}
    with pytest.raises(ConfigError, match=needle):
        make_node(RecorderNode, context=graph.context, params=params)


def test_existing_output_is_refused(graph, tmp_path):
    (tmp_path / 'b').mkdir()
    (tmp_path / 'b' / 'x').write_text('keep me')
    with pytest.raises(ConfigError, match='output'):
        make_node(RecorderNode, context=graph.context, params={'output': str(tmp_path / 'b')})


def _recorder_exe() -> str:
    exe = Path(sys.executable).with_name('recorder')
    return str(exe) if exe.exists() else shutil.which('recorder') or ''


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_recorder_process_stopped_by_signal_leaves_a_finished_bag(graph, tmp_path, sig):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.rosbag2 import Reader

    exe = _recorder_exe()
    if not exe:
        pytest.skip('recorder entry point not installed')
    topic = _ns() + '/ehs/power'
    bag = tmp_path / 'rec'
    proc = subprocess.Popen(
        [exe, '--ros-args', '-p', f'output:={bag}', '-p', f'topics:=[{topic}]',
         '-p', 'rescan_period_s:=0.05', '-p', 'chunk_interval_s:=0.05'],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=dict(os.environ))
    try:
        node = graph.add_node(rclpy.node.Node('src', context=graph.context,
                                              use_global_arguments=False))
        pub = node.create_publisher(Float64, topic, QoSProfile(depth=100))
        assert graph.wait_for_subscribers(pub, timeout_s=30.0), 'recorder never subscribed'
        n = 30
        for i in range(n):
            pub.publish(Float64(data=float(i)))

        def flushed() -> int:
            try:
                doc = yaml.safe_load((bag / 'metadata.yaml').read_text())
                return doc['rosbag2_bagfile_information']['message_count']
            except (OSError, KeyError, TypeError, yaml.YAMLError):
                return 0

        # The recorder's wall-clock flush makes the count visible in metadata.yaml.
        assert graph.spin_until(lambda: flushed() >= n, timeout_s=30.0)
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, out.decode()
    r = BagReader(bag)
    assert not r.truncated
    assert [m.data for _, _, m in r.messages()] == [float(i) for i in range(n)]
    with Reader(bag) as rr:
        assert rr.message_count == n
    with open(bag / 'rec_0.mcap', 'rb') as f:
        decoded = [d.data for _, _, _, d in
                   make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages()]
    assert decoded == [float(i) for i in range(n)]
