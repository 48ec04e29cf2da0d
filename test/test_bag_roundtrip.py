"""
Write-then-read roundtrip of every message type the project publishes, checked by independent
readers (rosbags, mcap-ros2-support, the raw mcap reader) and against rosbag2's metadata rules.
"""

from __future__ import annotations

import json
from pathlib import Path
import re
import sys

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
import pytest
import yaml

pytest.importorskip('rclpy')
from rclpy.serialization import serialize_message

sys.path.insert(0, str(Path(__file__).parent))
import test_bag_samples as S

from crane_ehs.bag import BagError, BagReader, BagWriter

SEP = '=' * 80
PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
              'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'}
SHARE = Path(sys.prefix) / 'share'
CUSTOM = {'scenario': 'lift_3t', 'params': json.dumps({'arm_m': 0.02, 'f_hz': 2.5})}


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('bags') / 'roundtrip'
    sched = S.schedule()
    with BagWriter(path, custom_data=CUSTOM, compression='zstd',
                   metadata={'crane_ehs': {'command': 'pytest'}}) as w:
        for topic, msg_type in S.TYPES.items():
            w.add_topic(topic, msg_type)
        written = []
        for topic, i, t in sched:
            # CDR padding bytes are not zeroed by rclpy, so the exact bytes are kept here.
            data = serialize_message(S.make(topic, i, t))
            written.append(data)
            w.write(topic, data, t)
    return path, sched, written


def _same(other, ref) -> None:
    """Assert that ``other`` (a rosbags / mcap_ros2 message) equals the rclpy message ``ref``."""
    if hasattr(ref, 'get_fields_and_field_types'):
        for name in ref.get_fields_and_field_types():
            _same(getattr(other, name), getattr(ref, name))
    elif isinstance(ref, (bytes, bytearray)):
        got = other if isinstance(other, (bytes, bytearray)) else bytes(list(
            other if hasattr(other, '__len__') else [other]))
        assert bytes(got) == bytes(ref)
    elif isinstance(ref, (str, bool, int, float)):
        assert other == ref
    else:  # sequences and arrays
        ref_list, other_list = list(ref), list(other)
        assert len(other_list) == len(ref_list)
        for o, r in zip(other_list, ref_list):
            _same(o, r)


def test_own_reader_returns_every_message_equal(bag):
    path, sched, written = bag
    r = BagReader(path)
    got = list(r.messages())
    assert [(t, ns) for t, ns, _ in got] == [(t, ns) for t, _, ns in sched]
    for (topic, _ns, msg), (_, i, t) in zip(got, sched):
        assert msg == S.make(topic, i, t)
    raw = list(r.messages(raw=True))
    assert [d for _, _, d in raw] == written
    assert r.custom_data['scenario'] == CUSTOM['scenario']
    assert json.loads(r.custom_data['params']) == {'arm_m': 0.02, 'f_hz': 2.5}
    assert r.custom_data['crane_ehs.version']
    assert r.metadata['crane_ehs'] == {'command': 'pytest'}
    assert not r.truncated


def test_fallback_decoder_from_the_stored_schema(bag, monkeypatch):
    import crane_ehs.bag.reader as reader_mod

    path, sched, _ = bag
    # As if no message package were installed: decode with mcap-ros2-support from the schema.
    monkeypatch.setattr(reader_mod, 'message_class', lambda msg_type: None)
    got = list(BagReader(path).messages())
    assert len(got) == len(sched)
    for (topic, _ns, msg), (_, i, t) in zip(got, sched):
        assert not hasattr(msg, 'get_fields_and_field_types')  # not an rclpy class
        _same(msg, S.make(topic, i, t))


def test_filters_by_topic_and_inclusive_time_range(bag):
    path, sched, _ = bag
    r = BagReader(path)
    lo, hi = sched[5][2], sched[20][2]
    got = [(t, ns) for t, ns, _ in r.messages(['/clock', '/diagnostics'], lo, hi)]
    want = [(t, ns) for t, _, ns in sched if t in ('/clock', '/diagnostics') and lo <= ns <= hi]
    assert got == want and want
    with pytest.raises(ValueError, match='/nope'):
        list(r.messages('/nope'))
    with pytest.raises(ValueError, match='after'):
        list(r.messages(None, hi, lo))


def test_rosbags_reads_directory_with_definitions_from_the_bag(bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    path, sched, _ = bag
    # An empty typestore: every type must be parsed from the schema text stored in the bag.
    with AnyReader([path], default_typestore=get_typestore(Stores.EMPTY)) as r:
        assert {c.topic: c.msgtype for c in r.connections} == S.TYPES
        assert r.message_count == len(sched)
        assert r.start_time == sched[0][2]
        out = [(c.topic, ts, r.deserialize(raw, c.msgtype)) for c, ts, raw in r.messages()]
    assert [(t, ns) for t, ns, _ in out] == [(t, ns) for t, _, ns in sched]
    for (topic, _ns, m), (_, i, t) in zip(out, sched):
        _same(m, S.make(topic, i, t))


def test_rosbags_reads_bare_mcap_and_metadata_fields(bag):
    from rosbags.rosbag2 import Reader

    path, sched, _ = bag
    with Reader(path) as r:
        assert r.ros_distro == 'jazzy'
        assert r.storage.metadata.custom['scenario'] == CUSTOM['scenario']
        assert r.message_count == len(sched)
        for c in r.connections:
            assert c.digest == _installed_hash(c.msgtype)
            assert c.ext.serialization_format == 'cdr'
            assert c.ext.offered_qos_profiles, c.topic
    # A bare file (rosbags reads its channels and statistics; it ignores the rosbag2 record,
    # and the channels' topic_type_hash, both checked in
    # test_mcap_records_are_as_rosbag2_writes_them).
    with Reader(path / 'roundtrip_0.mcap') as r:
        assert sum(1 for _ in r.messages()) == len(sched)
        assert {c.topic: c.msgtype for c in r.connections} == S.TYPES


def test_mcap_ros2_decoder_reads_every_message(bag):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    path, sched, _ = bag
    with open(path / 'roundtrip_0.mcap', 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        out = [(c.topic, m.log_time, d) for _, c, m, d in reader.iter_decoded_messages()]
    assert [(t, ns) for t, ns, _ in out] == [(t, ns) for t, _, ns in sched]
    for (_, _, decoded), (topic, i, t) in zip(out, sched):
        _same(decoded, S.make(topic, i, t))


def _installed_hash(msg_type: str) -> str:
    pkg, sub, name = msg_type.split('/')
    doc = json.loads((SHARE / pkg / sub / f'{name}.json').read_text())
    return next(h['hash_string'] for h in doc['type_hashes'] if h['type_name'] == msg_type)


def _closure(msg_type: str) -> set[str]:
    """Non-primitive field types reachable from msg_type, as 'pkg/Type' (rosbag2's headers)."""
    seen: set[str] = set()
    todo = [msg_type.replace('/msg/', '/')]
    while todo:
        pkg, name = todo.pop().split('/')
        for line in (SHARE / pkg / 'msg' / f'{name}.msg').read_text().splitlines():
            line = line.split('#', 1)[0].strip()
            if not line or '=' in line.split()[0]:
                continue
            base = re.sub(r'\[.*\]', '', line.split()[0])
            if base in PRIMITIVES or '=' in line and line.split()[0] in PRIMITIVES:
                continue
            full = base if '/' in base else f'{pkg}/{base}'
            if full not in seen:
                seen.add(full)
                todo.append(full)
    return seen


def test_mcap_records_are_as_rosbag2_writes_them(bag):
    from mcap.reader import make_reader

    path, _, _ = bag
    with open(path / 'roundtrip_0.mcap', 'rb') as f:
        reader = make_reader(f)
        header = reader.get_header()
        summary = reader.get_summary()
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert header.profile == 'ros2'
    assert header.library
    assert summary.statistics.message_count == sum(summary.statistics.channel_message_counts
                                                   .values())
    assert summary.chunk_indexes and all(c.compression == 'zstd' for c in summary.chunk_indexes)
    assert all(c.message_index_offsets for c in summary.chunk_indexes)
    schemas = {s.name: s for s in summary.schemas.values()}
    assert set(schemas) == set(S.TYPES.values())
    for msg_type, s in schemas.items():
        assert s.encoding == 'ros2msg'
        text = s.data.decode()
        pkg, _, name = msg_type.split('/')
        parts = text.split('\n' + SEP + '\n')
        assert parts[0] == (SHARE / pkg / 'msg' / f'{name}.msg').read_text()
        headers = {}
        for part in parts[1:]:
            first, _, body = part.partition('\n')
            assert first.startswith('MSG: ')
            headers[first[5:]] = body
        assert set(headers) == _closure(msg_type)
        for dep, body in headers.items():
            dpkg, dname = dep.split('/')
            assert body == (SHARE / dpkg / 'msg' / f'{dname}.msg').read_text()
    for ch in summary.channels.values():
        assert ch.message_encoding == 'cdr'
        assert ch.metadata['topic_type_hash'] == _installed_hash(S.TYPES[ch.topic])
        profiles = yaml.safe_load(ch.metadata['offered_qos_profiles'])
        assert profiles[0]['reliability'] in ('reliable', 'best_effort')
        assert set(profiles[0]) == {
            'history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
            'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions'}
    serialized = yaml.safe_load(meta['rosbag2']['serialized_metadata'])
    on_disk = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert serialized == on_disk


REQUIRED = {
    'version': int, 'storage_identifier': str, 'duration': dict, 'starting_time': dict,
    'message_count': int, 'topics_with_message_count': list, 'compression_format': str,
    'compression_mode': str, 'relative_file_paths': list, 'files': list, 'ros_distro': str,
}


def check_rosbag2_metadata(bag_dir: Path) -> dict:
    """rosbag2's reader contract for metadata.yaml version 9 (rosbag2_storage yaml.hpp)."""
    doc = yaml.safe_load((bag_dir / 'metadata.yaml').read_text())
    info = doc['rosbag2_bagfile_information']
    for key, typ in REQUIRED.items():
        assert isinstance(info[key], typ), key
    assert 'custom_data' in info
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['ros_distro'] == 'jazzy'
    for rel in info['relative_file_paths']:
        assert (bag_dir / rel).is_file()
    total = 0
    for entry in info['topics_with_message_count']:
        tm = entry['topic_metadata']
        assert set(tm) == {'name', 'type', 'serialization_format', 'offered_qos_profiles',
                           'type_description_hash'}
        assert tm['serialization_format'] == 'cdr'
        assert isinstance(tm['offered_qos_profiles'], list)
        assert tm['type_description_hash'] == _installed_hash(tm['type'])
        total += entry['message_count']
    assert total == info['message_count']
    assert [f['path'] for f in info['files']] == info['relative_file_paths']
    assert sum(f['message_count'] for f in info['files']) == info['message_count']
    return info


def test_metadata_yaml_follows_rosbag2_rules(bag):
    path, sched, _ = bag
    info = check_rosbag2_metadata(path)
    # ros2 bag play starts at starting_time: it must be the first log time, and the duration
    # must reach the last one.
    assert info['starting_time']['nanoseconds_since_epoch'] == sched[0][2]
    assert info['duration']['nanoseconds'] == sched[-1][2] - sched[0][2]
    assert info['message_count'] == len(sched)
    counts = {e['topic_metadata']['name']: e['message_count']
              for e in info['topics_with_message_count']}
    assert counts == {t: sum(1 for s in sched if s[0] == t) for t in S.TYPES}
    assert info['custom_data']['scenario'] == CUSTOM['scenario']


@pytest.mark.parametrize('compression', ['lz4', 'none'])
def test_other_compressions_roundtrip(tmp_path, compression):
    from mcap.reader import make_reader

    with BagWriter(tmp_path / 'b', compression=compression, chunk_interval_s=0.01) as w:
        w.add_topic('/x', 'std_msgs/msg/Float64')
        for i in range(50):
            w.write_message('/x', S.make('/crane/ehs/power', i, 0), i * 1_000_000)
    assert w.chunks_flushed >= 4  # 49 ms of log time in 10 ms chunks
    with open(tmp_path / 'b' / 'b_0.mcap', 'rb') as f:
        comp = {c.compression for c in make_reader(f).get_summary().chunk_indexes}
    assert comp == {'' if compression == 'none' else compression}
    got = [m.data for _, _, m in BagReader(tmp_path / 'b').messages()]
    assert got == [S.make('/crane/ehs/power', i, 0).data for i in range(50)]


def test_backwards_log_time_is_clamped_or_rejected_and_counted(tmp_path):
    data = serialize_message(S.make('/crane/ehs/power', 0, 0))
    for mode, expect in (('clamp', [10, 20, 20, 30]), ('reject', [10, 20, 30])):
        warns = pytest.warns(RuntimeWarning) if mode == 'clamp' else _nullctx()
        with warns, BagWriter(tmp_path / mode, time_order=mode) as w:
            w.add_topic('/x', 'std_msgs/msg/Float64')
            for t in (10, 20, 15, 30):
                w.write('/x', data, t)
        assert [ns for _, ns, _ in BagReader(tmp_path / mode).messages(raw=True)] == expect
        assert (w.clamped_count, w.rejected_count) == ((1, 0) if mode == 'clamp' else (0, 1))


class _nullctx:
    def __enter__(self):
        return self

    def __exit__(self, *a):
        return False


@pytest.mark.parametrize('kwargs, needle', [
    ({'compression': 'gzip'}, 'compression'),
    ({'chunk_interval_s': 0.0}, 'chunk_interval_s'),
    ({'chunk_interval_s': float('nan')}, 'chunk_interval_s'),
    ({'custom_data': {'a': 1}}, 'custom_data'),
    ({'time_order': 'sort'}, 'time_order'),
])
def test_bad_writer_arguments_raise_value_error_naming_them(tmp_path, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        BagWriter(tmp_path / 'b', **kwargs)


def test_bad_topics_and_times_are_rejected(tmp_path):
    with BagWriter(tmp_path / 'b') as w:
        with pytest.raises(ValueError, match='msg_type'):
            w.add_topic('/x', 'Float64')
        with pytest.raises(ValueError, match='topic'):
            w.add_topic('x', 'std_msgs/msg/Float64')
        w.add_topic('/x', 'std_msgs/msg/Float64')
        with pytest.raises(ValueError, match='already recorded'):
            w.add_topic('/x', 'std_msgs/msg/String')
        with pytest.raises(BagError, match='add_topic'):
            w.write('/y', b'', 0)
        with pytest.raises(ValueError, match='log_time_ns'):
            w.write('/x', b'', -5)
        with pytest.raises(ValueError, match='log_time_ns'):
            w.write('/x', b'', 1.5)
    with pytest.raises(BagError, match='not an empty directory'):
        BagWriter(tmp_path / 'b')
    with pytest.raises(BagError, match='closed'):
        w.add_topic('/z', 'std_msgs/msg/Float64')


def test_empty_bag_is_valid(tmp_path):
    from rosbags.rosbag2 import Reader

    with BagWriter(tmp_path / 'e') as w:
        w.add_topic('/x', 'std_msgs/msg/Float64')
    info = check_rosbag2_metadata(tmp_path / 'e')
    assert info['message_count'] == 0
    r = BagReader(tmp_path / 'e')
    assert r.message_count == 0 and r.start_ns is None and list(r.messages()) == []
    assert r.topics['/x'].message_count == 0
    with Reader(tmp_path / 'e') as rr:
        assert rr.message_count == 0


_text = st.text(st.characters(blacklist_categories=('Cs',), blacklist_characters='\x00'),
                max_size=30)


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(custom=st.dictionaries(_text.filter(bool), _text, max_size=6))
def test_any_custom_data_survives_metadata_yaml_and_the_mcap_record(tmp_path, custom):
    import tempfile

    path = Path(tempfile.mkdtemp(dir=tmp_path)) / 'bag'  # one per example
    with BagWriter(path, custom_data=custom) as w:
        w.add_topic('/x', 'std_msgs/msg/Float64')
        w.write('/x', b'\x00\x01\x00\x00' + bytes(8), 1)
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    stored = {str(k): v for k, v in info['custom_data'].items()}
    assert {k: v for k, v in stored.items() if k != 'crane_ehs.version'} == \
        {k: v for k, v in custom.items() if k != 'crane_ehs.version'}
    assert BagReader(path).custom_data == stored
    (path / 'metadata.yaml').unlink()  # now only the MCAP rosbag2 record holds it
    assert BagReader(path).custom_data == stored
