"""
Tier bag: the recorder's fast MCAP message path writes exactly what the ``mcap`` library's own
``Writer.add_message`` writes.
"""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st
import mcap.writer as mw
import pytest

from crane_ehs.bag import BagWriter
from crane_ehs.bag import writer as bag_writer

TOPICS = ['/a', '/b/c', '/clock']
# Falling times are part of the streams (clamped by the writer, which warns at close).
pytestmark = pytest.mark.filterwarnings('ignore:.*earlier than their predecessor')


def _write(path, plain: bool, ops, **kwargs) -> bytes:
    """Replay ``ops`` into a bag; ``plain``: through the library's unmodified ``add_message``."""
    w = BagWriter(path, custom_data={'k': 'v'}, time_order='clamp', **kwargs)
    if plain:
        # The library's own method, looked up on the base class (what the fast path replaces).
        w._mcap.add_message = mw.Writer.add_message.__get__(w._mcap)
    for op in ops:
        if op[0] == 'topic':
            w.add_topic(op[1], 'std_msgs/msg/String')
        elif op[0] == 'flush':
            w.flush()
        else:
            _, topic, data, t_ns, pub_ns = op
            w.write(topic, data, t_ns, pub_ns)
    w.close()
    return w.file_path.read_bytes()


def _ops(rng: random.Random, n: int):
    """Topics added on the way, messages with times that mostly rise (some fall: clamped),
    payloads from empty to larger than a small chunk, explicit flushes."""
    ops = [('topic', TOPICS[0])]
    known = [TOPICS[0]]
    t = 0
    for _ in range(n):
        r = rng.random()
        if r < 0.03 and len(known) < len(TOPICS):
            known.append(TOPICS[len(known)])
            ops.append(('topic', known[-1]))
        elif r < 0.06:
            ops.append(('flush',))
        else:
            t += rng.choice([0, 1, 1000, 10**6, 3 * 10**8]) - (5 if rng.random() < 0.05 else 0)
            t = max(t, 0)
            data = rng.randbytes(rng.choice([0, 4, 12, 97, 3000]))
            pub = None if rng.random() < 0.5 else rng.randrange(0, 2**63)
            ops.append(('msg', rng.choice(known), data, t, pub))
    return ops


def test_fast_path_is_in_use():
    # Otherwise the comparisons below would compare the library with itself.
    assert bag_writer._writer_class() is not mw.Writer
    assert issubclass(bag_writer._writer_class(), mw.Writer)


@pytest.mark.parametrize('compression', ['zstd', 'none'])
def test_fast_path_writes_the_same_bytes_as_the_library(tmp_path, compression):
    ops = _ops(random.Random(7), 3000)
    kw = {'compression': compression, 'chunk_interval_s': 0.5, 'chunk_size_bytes': 20_000}
    # Same bag name: the name is part of the file (rosbag2 metadata record).
    fast = _write(tmp_path / 'fast' / 'bag', False, ops, **kw)
    plain = _write(tmp_path / 'plain' / 'bag', True, ops, **kw)
    assert fast == plain
    # ... and that file holds every message, in order, at its clamped log time.
    from mcap.reader import make_reader

    with open(tmp_path / 'fast' / 'bag' / 'bag_0.mcap', 'rb') as f:
        got = [(c.topic, m.log_time, m.publish_time, m.data)
               for _, c, m in make_reader(f).iter_messages(log_time_order=False)]
    want, last = [], 0
    for op in ops:
        if op[0] == 'msg':
            _, topic, data, t_ns, pub_ns = op
            last = max(last, t_ns)
            want.append((topic, last, last if pub_ns is None else pub_ns, data))
    assert got == want


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 200))
def test_fast_path_matches_the_library_on_random_streams(tmp_path_factory, seed, n):
    d = tmp_path_factory.mktemp('w')
    ops = _ops(random.Random(seed), n)
    kw = {'compression': 'none', 'chunk_interval_s': 0.1, 'chunk_size_bytes': 4096}
    assert _write(d / 'fast' / 'bag', False, ops, **kw) == \
        _write(d / 'plain' / 'bag', True, ops, **kw)


def test_fast_path_is_limited_to_the_range_pinned_in_setup_py():
    import importlib.metadata
    from pathlib import Path
    import re

    from packaging.requirements import Requirement

    setup_py = (Path(__file__).resolve().parent.parent / 'setup.py').read_text()
    pinned = Requirement(re.search(r"'(mcap[<>=!~][^']*)'", setup_py).group(1)).specifier
    installed = next(Requirement(r).specifier for r in importlib.metadata.requires('crane_ehs')
                     if Requirement(r).name == 'mcap')
    assert installed == pinned, 'the installed metadata is stale: pip install -e . again'
    for v in ('0.9', '1.0.0', '1.5.9', '1.6.0', '1.6.3', '1.7.0', '2.0', 'not-a-version'):
        assert bag_writer.fast_path_verified(v) == (v in pinned), v


def test_outside_the_range_the_public_api_writes_the_same_file(tmp_path, monkeypatch):
    import importlib.metadata

    from rosbags.rosbag2 import Reader

    ops = _ops(random.Random(7), 400)
    fast = _write(tmp_path / 'fast', False, ops)
    real_version = importlib.metadata.version

    def version(name):  # an mcap release the fast path was never verified against
        return '99.0' if name == 'mcap' else real_version(name)
    monkeypatch.setattr(importlib.metadata, 'version', version)
    monkeypatch.setattr(bag_writer, '_WRITER_CLASS', None)
    assert bag_writer._writer_class() is mw.Writer
    w = BagWriter(tmp_path / 'probe')
    assert type(w._mcap) is mw.Writer
    w.close()
    # The library's writer has no level setting: the bag says it used the library's.
    w = BagWriter(tmp_path / 'probe-level', compression_level=1)
    assert w.compression_level is None
    w.close()
    _write(tmp_path / 'plain', False, ops)
    from mcap.reader import make_reader

    def records(path):
        with open(path, 'rb') as f:
            return [(c.topic, m.log_time, m.publish_time, m.data)
                    for _, c, m in make_reader(f).iter_messages(log_time_order=False)]
    assert records(tmp_path / 'plain' / 'plain_0.mcap') == \
        records(tmp_path / 'fast' / 'fast_0.mcap')
    assert fast  # the fast path's file, from before the version was faked
    with Reader(tmp_path / 'plain') as r:
        assert r.message_count == sum(1 for op in ops if op[0] == 'msg')


def _rows_ops(rng: random.Random, n_blocks: int):
    """Blocks of rows (one fixed-size message per stream a row) with single messages between
    them, times rising in steps from 0 to several chunk intervals."""
    ops = [('topic', t) for t in TOPICS]
    t = 0
    for _ in range(n_blocks):
        if rng.random() < 0.3:
            ops.append(('msg', rng.choice(TOPICS), rng.randbytes(rng.choice([0, 40, 300])),
                        t, None))
        if rng.random() < 0.05:
            ops.append(('flush',))
        m = rng.choice([1, 2, 7, 50, 400])
        steps = [rng.choice([0, 1, 10**6, 10**7, 2 * 10**8]) for _ in range(m)]
        times = [t + sum(steps[:i + 1]) for i in range(m)]
        t = times[-1]
        streams = [(topic, [rng.randbytes(size) for _ in range(m)])
                   for topic, size in zip(rng.sample(TOPICS, rng.randint(1, 3)),
                                          [12, rng.choice([0, 12, 470]), 12])]
        extra = []
        for r in sorted(rng.choice([[], [0], [m], [m // 2, m // 2], [1, m]])):
            r = min(r, m)
            extra.append((r, rng.choice(TOPICS), rng.randbytes(rng.choice([0, 85, 3000])),
                          times[r] if r < m else times[-1]))
        ops.append(('rows', times, streams, extra))
    return ops


def _write_rows(path, rows: bool, ops, **kwargs) -> bytes:
    """Replay ``ops``; ``rows``: blocks through write_rows, else every message through write."""
    import numpy as np

    w = BagWriter(path, custom_data={'k': 'v'}, **kwargs)
    for op in ops:
        if op[0] == 'topic':
            w.add_topic(op[1], 'std_msgs/msg/String')
        elif op[0] == 'flush':
            w.flush()
        elif op[0] == 'msg':
            w.write(op[1], op[2], op[3], op[4])
        elif rows:
            _, times, streams, extra = op
            w.write_rows(np.array(times, dtype=np.int64), [
                (topic, np.frombuffer(b''.join(msgs), dtype=np.uint8).reshape(len(times), -1))
                for topic, msgs in streams], extra)
        else:
            _, times, streams, extra = op
            for i in range(len(times) + 1):
                for r, topic, data, t_ns in extra:
                    if r == i:
                        w.write(topic, data, t_ns)
                for topic, msgs in streams:
                    if i < len(times):
                        w.write(topic, msgs[i], times[i])
    w.close()
    assert w.clamped_count == 0
    return w.file_path.read_bytes()


@pytest.mark.parametrize('compression', ['zstd', 'none'])
def test_write_rows_writes_the_same_bytes_as_one_write_a_message(tmp_path, compression):
    ops = _rows_ops(random.Random(11), 300)
    # Small chunks: they close by size and by time inside blocks, also inside a row.
    kw = {'compression': compression, 'chunk_interval_s': 0.5, 'chunk_size_bytes': 5000}
    rows = _write_rows(tmp_path / 'rows' / 'bag', True, ops, **kw)
    single = _write_rows(tmp_path / 'single' / 'bag', False, ops, **kw)
    assert rows == single
    from mcap.reader import make_reader

    with open(tmp_path / 'rows' / 'bag' / 'bag_0.mcap', 'rb') as f:
        reader = make_reader(f)
        n = sum(1 for _ in reader.iter_messages())
        chunks = len(reader.get_summary().chunk_indexes)
    assert n > 10_000 and chunks > 50


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 40),
       size=st.sampled_from([1024, 3000, 10**6]))
def test_write_rows_matches_single_writes_on_random_blocks(tmp_path_factory, seed, n, size):
    d = tmp_path_factory.mktemp('r')
    ops = _rows_ops(random.Random(seed), n)
    kw = {'compression': 'none', 'chunk_interval_s': 0.1, 'chunk_size_bytes': size}
    assert _write_rows(d / 'rows' / 'bag', True, ops, **kw) == \
        _write_rows(d / 'single' / 'bag', False, ops, **kw)


def test_write_rows_falls_back_to_write_for_falling_times(tmp_path):
    """Times before the last message take write()'s clamp rule, as single writes do."""
    import numpy as np

    w = BagWriter(tmp_path / 'bag')
    w.add_topic('/a', 'std_msgs/msg/String')
    w.write('/a', b'x', 100)
    w.write_rows(np.array([50, 60, 200]), [('/a', np.zeros((3, 2), dtype=np.uint8))])
    assert w.clamped_count == 2 and w.count('/a') == 4
    with pytest.raises(ValueError, match='uint8 array of shape'):
        w.write_rows(np.array([300]), [('/a', np.zeros((2, 2), dtype=np.uint8))])
    with pytest.raises(ValueError, match='non-decreasing'):
        w.write_rows(np.array([300]), [('/a', np.zeros((1, 2), dtype=np.uint8))],
                     [(1, '/a', b'', 300), (0, '/a', b'', 300)])
    with pytest.warns(RuntimeWarning, match='earlier than their predecessor'):
        w.close()


def test_zstd_level_changes_only_the_compressed_chunk_bytes(tmp_path):
    from mcap.reader import make_reader
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader
    import zstandard

    ops = _ops(random.Random(11), 3000)
    kw = {'chunk_interval_s': 0.5, 'chunk_size_bytes': 20_000}
    paths = {lvl: tmp_path / str(lvl) / 'bag' for lvl in (None, 1, 19)}
    for lvl, p in paths.items():
        _write(p, False, ops, compression='zstd', compression_level=lvl, **kw)
    with BagWriter(tmp_path / 'probe', compression_level=1) as w:
        assert w.compression_level == 1

    def records(p):
        with open(p / 'bag_0.mcap', 'rb') as f:
            return list(StreamReader(f, emit_chunks=True).records)

    base = records(paths[None])
    assert sum(isinstance(r, Chunk) for r in base) > 10
    for lvl in (1, 19):
        recs = records(paths[lvl])
        assert len(recs) == len(base)
        for r, b in zip(recs, base):
            if not isinstance(r, Chunk):
                # Summary records hold file offsets, which follow the compressed sizes.
                if type(r).__name__ not in ('ChunkIndex', 'MetadataIndex', 'Footer',
                                            'SummaryOffset'):
                    assert r == b
                continue
            raw = zstandard.ZstdDecompressor().decompress(b.data)
            assert zstandard.ZstdDecompressor().decompress(r.data) == raw
            # ... compressed by zstd at the level asked for.
            assert r.data == zstandard.ZstdCompressor(level=lvl).compress(raw)
            assert (r.compression, r.uncompressed_size, r.uncompressed_crc) == \
                (b.compression, b.uncompressed_size, b.uncompressed_crc)
        with open(paths[lvl] / 'bag_0.mcap', 'rb') as f, \
                open(paths[None] / 'bag_0.mcap', 'rb') as g:
            got = [(c.topic, m.log_time, m.data) for _, c, m in make_reader(f).iter_messages()]
            want = [(c.topic, m.log_time, m.data) for _, c, m in make_reader(g).iter_messages()]
        assert got == want and got
        # rosbags (rosbag2's metadata.yaml, its own MCAP reader) reads the same records.
        from rosbags.highlevel import AnyReader

        with AnyReader([paths[lvl]]) as r:
            seen = [(c.topic, t, raw) for c, t, raw in r.messages()]
        assert sorted(seen, key=lambda x: x[1]) == sorted(got, key=lambda x: x[1])


@pytest.mark.parametrize('kw', [{'compression_level': 0}, {'compression_level': 23},
                                {'compression_level': True}, {'compression_level': 1.0},
                                {'compression_level': 1, 'compression': 'lz4'}])
def test_bad_compression_level_is_a_clear_error(tmp_path, kw):
    with pytest.raises(ValueError, match='compression_level'):
        BagWriter(tmp_path / 'b', **kw)


def test_add_topics_declares_what_add_topic_does_with_one_metadata_write(tmp_path, monkeypatch):
    """add_topics: the same MCAP file and metadata.yaml as add_topic in turn, one rewrite."""
    from rclpy.qos import QoSProfile

    topics = [('/a', 'std_msgs/msg/String', None), ('/b', 'std_msgs/msg/Float64',
                                                    [QoSProfile(depth=5)]),
              ('/a', 'std_msgs/msg/String', None)]  # a repeat is a no-op, as in add_topic
    files = {}
    writes = []
    real = bag_writer.BagWriter._write_metadata_file
    monkeypatch.setattr(bag_writer.BagWriter, '_write_metadata_file',
                        lambda self, final: (writes.append(final), real(self, final)))
    for how in ('single', 'batchy'):
        w = BagWriter(tmp_path / how, time_order='clamp')
        n0 = len(writes)
        if how == 'single':
            for topic, typ, qos in topics:
                w.add_topic(topic, typ, offered_qos_profiles=qos)
        else:
            w.add_topics(topics)
        assert len(writes) - n0 == (2 if how == 'single' else 1)
        meta = (tmp_path / how / 'metadata.yaml').read_text()
        w.write('/b', b'\x00\x01\x00\x00' + bytes(8), 5)
        w.close()
        files[how] = (meta, (tmp_path / how / f'{how}_0.mcap').read_bytes())
    assert files['batchy'][0].replace('batchy', 'single') == files['single'][0]
    assert files['batchy'][1].replace(b'batchy', b'single') == files['single'][1]
    assert 'std_msgs/msg/Float64' in files['batchy'][0]


def test_add_topics_rejects_a_bad_entry_and_keeps_the_earlier_ones(tmp_path):
    w = BagWriter(tmp_path / 'bag')
    with pytest.raises(ValueError, match='fully qualified'):
        w.add_topics([('/ok', 'std_msgs/msg/String'), ('bad name', 'std_msgs/msg/String')])
    assert w.topics == {'/ok': 'std_msgs/msg/String'}
    assert 'name: /ok' in (tmp_path / 'bag' / 'metadata.yaml').read_text()
    # One entry instead of a list of them, or a malformed entry: named in the error.
    for bad in (('/x', 'std_msgs/msg/String'), [('/x',)],
                [('/x', 'std_msgs/msg/String', None, 1)]):
        with pytest.raises(ValueError, match='expected \\(topic, type'):
            w.add_topics(bad)
    assert w.topics == {'/ok': 'std_msgs/msg/String'}
    w.close()
