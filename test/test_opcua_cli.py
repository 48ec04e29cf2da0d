"""``crane-ehs opcua-server`` as a product: a separate process on loopback, found by browsing."""

from pathlib import Path
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip('asyncua')

from crane_ehs.opcua.client import BridgeClient  # noqa: E402
from crane_ehs.opcua.config import BridgeParams  # noqa: E402
from crane_ehs.testing import free_tcp_port  # noqa: E402

pytestmark = pytest.mark.timeout(180)

NODESETS = Path(__file__).resolve().parents[1] / '..' / 'shared' / 'vendor' / 'opcua-nodesets'



def server(*args):
    port = free_tcp_port()
    p = subprocess.Popen([sys.executable, '-m', 'crane_ehs.cli', 'opcua-server', '--port',
                          str(port), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    line = p.stdout.readline()
    assert line.startswith('serving opc.tcp://127.0.0.1:'), (line, p.stderr.read())
    return p, f'opc.tcp://127.0.0.1:{port}'


def collect(endpoint, n, **params):
    got = []
    c = BridgeClient(BridgeParams(endpoint=endpoint, **params),
                     lambda t, a, r: got.append((t, a, r)))
    c.start()
    end = time.monotonic() + 60
    while len(got) < n and time.monotonic() < end:
        time.sleep(0.05)
    c.stop()
    # Stamps as integers [ns]: a float64 cannot hold them to the nanosecond.
    return np.array([t for t, _, _ in got], dtype=np.int64), np.array(
        [(a, r) for _, a, r in got]), c


def stop(p):
    p.terminate()
    p.wait(20)


@pytest.mark.parametrize('nodesets', [False, True], ids=['subset', 'official-nodesets'])
def test_server_is_found_by_browsing_for_the_hoist(nodesets):
    extra = []
    if nodesets:
        if not (NODESETS / 'Opc.Ua.CranesHoists.NodeSet2.xml').is_file():
            pytest.skip(f'official NodeSet2 files not found at {NODESETS}')
        extra = ['--nodesets', str(NODESETS)]
    p, ep = server('--rate', '5', '--duration', '20', '--lead-in', '2', '--keep-serving',
                   *extra)
    try:
        stamps, got, c = collect(ep, 200)      # no axis_path, no node ids: discovery
        assert c.variables.names['speed'] == 'ParameterSet/ActualSpeed'
        assert got.shape[0] >= 200
        assert np.all(np.isfinite(got))
        # 100 Hz in source time through the lead-in and the scenario, none lost.
        assert np.all(np.diff(stamps) == 10_000_000)
    finally:
        stop(p)


def test_csv_recording_is_served(tmp_path):
    t = np.arange(0, 2.0, 0.01)
    v = 0.2 * np.sin(np.pi * t)
    x = np.cumsum(v) * 0.01
    csv = tmp_path / 'hoist.csv'
    np.savetxt(csv, np.column_stack([t, x, v]), delimiter=',', comments='',
               header='t_s,bottom_block_position,bottom_block_velocity')
    p, ep = server('--from', str(csv), '--rate', '2', '--keep-serving')
    try:
        stamps, got, _ = collect(ep, 20, kind='hook_speed')
        # The bridge's rate is the recording's hook speed through the reeving, v / R4; the
        # stamps keep the recording's 10 ms spacing.
        assert np.all(np.diff(stamps) == 10_000_000)
        k = (stamps - stamps[0]) // 10_000_000
        i0 = int(np.argmin(np.abs(v / 0.14 - got[0, 1])))
        np.testing.assert_allclose(got[:, 1], v[i0 + k] / 0.14, rtol=1e-9, atol=1e-12)
    finally:
        stop(p)


def test_bad_arguments_give_one_line():
    out = subprocess.run([sys.executable, '-m', 'crane_ehs.cli', 'opcua-server', '--host',
                          '0.0.0.0', '--users', '/nonexistent/users.txt'],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert 'every network interface' in out.stderr            # the 0.0.0.0 warning
    err = [ln for ln in out.stderr.splitlines() if 'error' in ln]
    assert len(err) == 1 and '/nonexistent/users.txt' in err[0]
    assert 'Traceback' not in out.stderr


def test_bag_recording_is_served(tmp_path):
    pytest.importorskip('rclpy')
    from crane_ehs.bag import BagReader
    from crane_ehs.simulation import ChainConfig, OfflineRun

    OfflineRun(ChainConfig.load(duration_s=3.0), tmp_path, record_rate_hz=100.0).run()
    with BagReader(tmp_path / 'bag') as r:
        rows = [(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec,
                 m.velocity[list(m.name).index('bottom_block')])
                for _, _, m in r.messages('/crane/joint_states')]
    by_t = dict(rows)
    p, ep = server('--from', str(tmp_path / 'bag'), '--rate', '1', '--keep-serving')
    try:
        stamps, got, _ = collect(ep, 30, kind='hook_speed')
        assert np.all(np.diff(stamps) == 10_000_000)
        # The bag's bottom-block speed, through the reeving, at the same sim times: the
        # served stamps are the bag's plus a whole number of seconds (the server's epoch).
        def matches(off):
            return all(int(t - off) in by_t and abs(r - by_t[int(t - off)] / 0.14) <= 1e-9
                       * max(1.0, abs(r)) for t, (_, r) in zip(stamps, got))

        assert np.ptp(got[:, 1]) > 1e-3         # the hook moves: the match is not trivial
        base = (stamps[0] - rows[-1][0]) // 10**9 * 10**9
        assert sum(matches(base + k * 10**9) for k in range(-1, 6)) == 1
    finally:
        stop(p)
