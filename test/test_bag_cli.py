"""``crane-ehs bag-info``: the summary matches the bag, and a broken bag is a one-line error."""

from __future__ import annotations

import json
from pathlib import Path
import sys

import pytest

pytest.importorskip('rclpy')
sys.path.insert(0, str(Path(__file__).parent))
import test_bag_samples as S

from crane_ehs.bag import BagWriter
from crane_ehs.cli import main


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('cli') / 'info'
    sched = S.schedule(n_per_topic=3)
    with BagWriter(path, custom_data={'scenario': 'lift'}) as w:
        for topic, msg_type in S.TYPES.items():
            w.add_topic(topic, msg_type)
        for topic, i, t in sched:
            w.write_message(topic, S.make(topic, i, t), t)
    return path, sched


def test_text_summary_lists_every_topic_with_type_and_count(bag, capsys):
    path, sched = bag
    assert main(['bag-info', str(path)]) == 0
    out = capsys.readouterr().out
    for topic, msg_type in S.TYPES.items():
        line = next(ln for ln in out.splitlines() if f'Topic: {topic} ' in ln)
        assert f'Type: {msg_type}' in line and '| Count: 3 |' in line
    assert f'Messages:          {len(sched)}' in out
    assert f'Duration:          {(sched[-1][2] - sched[0][2]) / 1e9:.9f}s' in out
    assert 'scenario: lift' in out and 'ROS Distro:        jazzy' in out


def test_json_summary(bag, capsys):
    path, sched = bag
    assert main(['bag-info', str(path / 'info_0.mcap'), '--json']) == 0
    info = json.loads(capsys.readouterr().out)
    assert info['message_count'] == len(sched)
    assert (info['start_ns'], info['end_ns']) == (sched[0][2], sched[-1][2])
    assert {t['name']: t['type'] for t in info['topics']} == S.TYPES
    assert info['custom_data']['scenario'] == 'lift' and not info['truncated']


def test_broken_bag_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / 'bad.mcap'
    bad.write_bytes(b'not a bag at all')
    assert main(['bag-info', str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count('\n') == 0 and f'{bad}: not an MCAP file' in err
