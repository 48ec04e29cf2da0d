"""
Interrupted recordings: a writer process stopped by SIGINT/SIGTERM leaves a finished bag that
every reader opens; one killed by SIGKILL leaves a file whose complete chunks read back; cut or
damaged files give a BagError that names the file and the problem.
"""

from __future__ import annotations

import os
from pathlib import Path
import select
import signal
import subprocess
import sys
import time

import pytest
import yaml

pytest.importorskip('rclpy')

from crane_ehs.bag import BagError, BagReader, BagWarning, BagWriter

# A writer process: 1 ms of log time per Float64 message, a chunk every 20 ms of log time; it
# prints the number of messages safely flushed each time a chunk is closed. Signals set a flag
# that ends the loop between writes, as rclpy's handlers do for the recorder node; 'int' then
# leaves the with-block (close), 'term' just returns and leaves closing to atexit.
WRITER = r"""
import signal, sys
from crane_ehs.bag import BagWriter
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64
mode, path = sys.argv[1], sys.argv[2]
stop = []
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
w = BagWriter(path, chunk_interval_s=0.02, custom_data={'mode': mode})
w.add_topic('/crane/ehs/power', 'std_msgs/msg/Float64')
flushed = 0
i = 0
def loop():
    global flushed, i
    while not stop:
        w.write('/crane/ehs/power', serialize_message(Float64(data=float(i))), i * 1_000_000)
        i += 1
        if w.chunks_flushed != flushed:
            flushed = w.chunks_flushed
            print('flushed', w.flushed_count, flush=True)
if mode == 'int':
    with w:
        loop()
else:
    loop()
"""


def _start(mode: str, path: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    return subprocess.Popen([sys.executable, '-c', WRITER, mode, str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)


def _wait_flushes(proc: subprocess.Popen, n: int, timeout_s: float = 60.0) -> int:
    """Read the child's 'flushed N' lines until n were seen; return the last N."""
    deadline = time.monotonic() + timeout_s
    seen, last = 0, 0
    buf = b''
    while seen < n:
        remaining = deadline - time.monotonic()
        assert remaining > 0, 'writer did not flush in time'
        ready, _, _ = select.select([proc.stdout], [], [], remaining)
        if not ready:
            continue
        chunk = os.read(proc.stdout.fileno(), 4096)
        assert chunk, f'writer exited: {proc.stderr.read().decode()}'
        buf += chunk
        *lines, buf = buf.split(b'\n')
        for line in lines:
            if line.startswith(b'flushed'):
                seen += 1
                last = int(line.split()[1])
    return last


def _check_finished(path: Path, mode: str) -> int:
    from mcap.reader import make_reader
    from rosbags.rosbag2 import Reader

    r = BagReader(path)
    assert not r.truncated
    n = r.message_count
    values = [m.data for _, _, m in r.messages()]
    assert values == [float(i) for i in range(n)]
    assert r.custom_data['mode'] == mode
    with Reader(path) as rr:
        assert rr.message_count == n
    with open(path / f'{path.name}_0.mcap', 'rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics.message_count == n
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['message_count'] == n
    return n


@pytest.mark.parametrize('mode, sig', [('int', signal.SIGINT), ('term', signal.SIGTERM)])
def test_sigint_and_sigterm_leave_a_finished_bag(tmp_path, mode, sig):
    path = tmp_path / f'stop_{mode}'
    proc = _start(mode, path)
    try:
        flushed = _wait_flushes(proc, 3)
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    n = _check_finished(path, mode)
    assert n >= flushed > 0


def test_sigkill_loses_at_most_the_open_chunk(tmp_path):
    path = tmp_path / 'killed'
    proc = _start('kill', path)
    try:
        flushed = _wait_flushes(proc, 3)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    with pytest.warns(BagWarning, match='unfinished'):
        r = BagReader(path)
    assert r.truncated
    values = [m.data for _, _, m in r.messages()]
    assert len(values) == r.message_count >= flushed > 0
    assert values == [float(i) for i in range(len(values))]
    # metadata.yaml was rewritten at each flush: it describes data that is really in the file.
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert flushed <= info['message_count'] <= r.message_count
    assert info['starting_time']['nanoseconds_since_epoch'] == 0

    # Other tools refuse the unfinished file; the recovered copy opens everywhere.
    from rosbags.rosbag2 import Reader, ReaderError

    from crane_ehs.bag import recover

    with pytest.raises(ReaderError), Reader(path) as rr:
        list(rr.messages())
    assert recover(path, tmp_path / 'fixed') == len(values)
    with Reader(tmp_path / 'fixed') as rr:
        assert rr.message_count == len(values)
    fixed = BagReader(tmp_path / 'fixed')
    assert not fixed.truncated and fixed.custom_data['mode'] == 'kill'
    assert [m.data for _, _, m in fixed.messages()] == values
    assert fixed.custom_data['crane_ehs.recovered_from'] == str(path)


@pytest.fixture
def finished(tmp_path):
    """A finished bag of 400 Float64 messages in 20 chunks; returns (mcap path, messages)."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64

    path = tmp_path / 'whole'
    with BagWriter(path, chunk_interval_s=0.02) as w:
        w.add_topic('/x', 'std_msgs/msg/Float64')
        for i in range(400):
            w.write('/x', serialize_message(Float64(data=float(i))), i * 1_000_000)
    assert w.chunks_flushed == 20
    return path / 'whole_0.mcap'


def _chunk_spans(mcap_path: Path):
    from mcap.reader import make_reader

    with open(mcap_path, 'rb') as f:
        idx = make_reader(f).get_summary().chunk_indexes
    return [(c.chunk_start_offset, c.chunk_length) for c in idx]


def test_file_cut_inside_a_chunk_reads_the_chunks_before_it(finished, tmp_path):
    spans = _chunk_spans(finished)
    start, length = spans[7]
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(finished.read_bytes()[:start + length // 2])
    with pytest.warns(BagWarning, match=str(cut)):
        r = BagReader(cut)
    assert r.truncated
    assert [m.data for _, _, m in r.messages()] == [float(i) for i in range(7 * 20)]
    assert r.topics['/x'].message_count == 140
    assert (r.start_ns, r.end_ns) == (0, 139_000_000)


def test_file_cut_inside_the_first_chunk_has_no_messages_but_opens(finished, tmp_path):
    start, _length = _chunk_spans(finished)[0]
    cut = tmp_path / 'cut0.mcap'
    cut.write_bytes(finished.read_bytes()[:start + 20])
    with pytest.warns(BagWarning, match='unfinished'):
        r = BagReader(cut)
    assert r.truncated and r.message_count == 0 and list(r.messages()) == []


def test_directory_without_metadata_yaml_is_read_from_the_mcap(finished):
    (finished.parent / 'metadata.yaml').unlink()
    r = BagReader(finished.parent)
    assert r.message_count == 400 and r.custom_data['crane_ehs.version']
    assert r.ros_distro == 'jazzy'


def test_corrupt_chunk_raises_bag_error_naming_file(finished, tmp_path):
    start, length = _chunk_spans(finished)[3]
    data = bytearray(finished.read_bytes())
    for k in range(start + length // 2, start + length // 2 + 8):
        data[k] ^= 0xFF
    bad = tmp_path / 'bad.mcap'
    bad.write_bytes(bytes(data))
    r = BagReader(bad)  # the summary is intact; the damage shows when the chunk is read
    with pytest.raises(BagError, match=rf'{bad}: .*corrupt'):
        list(r.messages())
    # The same damage in an unfinished file is found while scanning it.
    torn = tmp_path / 'bad_torn.mcap'
    torn.write_bytes(bytes(data[:_chunk_spans(finished)[10][0] + 5]))
    with pytest.raises(BagError, match=rf'{torn}: chunk at byte {start} is corrupt'):
        BagReader(torn)


@pytest.mark.parametrize('content, needle', [
    (b'', 'not an MCAP file'),
    (b'\x89MCA', 'not an MCAP file'),
    (b'PK\x03\x04 this is a zip file, not a bag' * 4, 'not an MCAP file'),
])
def test_non_mcap_files_raise_bag_error(tmp_path, content, needle):
    p = tmp_path / 'x.mcap'
    p.write_bytes(content)
    with pytest.raises(BagError, match=rf'{p}: {needle}'):
        BagReader(p)


def test_missing_and_empty_paths_raise_bag_error(tmp_path):
    with pytest.raises(BagError, match='no such bag'):
        BagReader(tmp_path / 'nope')
    with pytest.raises(BagError, match='holds no .mcap'):
        BagReader(tmp_path)
    (tmp_path / 'metadata.yaml').write_text('just: [a, list')
    with pytest.raises(BagError, match='metadata.yaml: cannot parse'):
        BagReader(tmp_path)


def test_foreign_unchunked_mcap_reads_as_finished(tmp_path):
    """A file from another writer (mcap library, no chunks, no rosbag2 record) is not 'cut'."""
    from mcap.writer import Writer
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64

    from crane_ehs.bag.definitions import message_definition

    p = tmp_path / 'foreign.mcap'
    with open(p, 'wb') as f:
        w = Writer(f, use_chunking=False)
        w.start(profile='ros2', library='test')
        d = message_definition('std_msgs/msg/Float64')
        sid = w.register_schema('std_msgs/msg/Float64', 'ros2msg', d.text.encode())
        cid = w.register_channel('/y', 'cdr', sid)
        for i in range(5):
            w.add_message(cid, 100 + i, serialize_message(Float64(data=i / 2)), 100 + i)
        w.finish()
    r = BagReader(p)
    assert not r.truncated and r.message_count == 5
    assert [(ns, m.data) for _, ns, m in r.messages()] == [(100 + i, i / 2) for i in range(5)]


def test_exception_inside_write_leaves_the_file_unfinished_not_damaged(tmp_path, monkeypatch):
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64

    path = tmp_path / 'torn'
    w = BagWriter(path, chunk_interval_s=0.02)
    w.add_topic('/x', 'std_msgs/msg/Float64')
    for i in range(100):
        w.write('/x', serialize_message(Float64(data=float(i))), i * 1_000_000)

    def torn(*args, **kwargs):
        raise KeyboardInterrupt  # as if the signal arrived inside the MCAP library

    monkeypatch.setattr(w._mcap, 'add_message', torn)
    with pytest.raises(KeyboardInterrupt):
        w.write('/x', b'', 200_000_000)  # past the chunk span: the open chunk is flushed first
    flushed = w.flushed_count
    assert flushed == 100
    with pytest.warns(RuntimeWarning, match='interrupted'):
        w.close()
    with pytest.warns(BagWarning, match='unfinished'):
        r = BagReader(path)
    assert [m.data for _, _, m in r.messages()] == [float(i) for i in range(flushed)]
