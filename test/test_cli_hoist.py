"""``crane-ehs hoist``: writes the CSV with the documented columns and the Figure 8 PNG."""

import csv
from pathlib import Path

import pytest

from crane_ehs.cli import main

pytestmark = pytest.mark.timeout(120)

CONFIG = Path(__file__).resolve().parents[1] / 'config'
REQUIRED = ['t_s', 'load_position_m', 'load_velocity_m_per_s', 'girder_deflection_m',
            'girder_acceleration_m_per_s2', 'motor_torque_n_m', 'motor_speed_rad_per_s',
            'sheave_angle_rad', 'sheave_velocity_rad_per_s', 'rope_force_1_n', 'rope_force_2_n']


def _read(path):
    with open(path, newline='') as fh:
        rows = list(csv.reader(fh))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def test_default_run_writes_csv_png_and_summary(tmp_path, capsys):
    rc = main(['hoist', '--duration', '2', '--config', str(CONFIG / 'hoist.yaml'),
               '--out', str(tmp_path)])
    assert rc == 0
    header, rows = _read(tmp_path / 'hoist.csv')
    assert header[0] == 't_s'
    assert set(REQUIRED) <= set(header)
    assert len(rows) == 2000
    t = [r[0] for r in rows]
    assert t[0] == pytest.approx(1e-3) and t[-1] == pytest.approx(2.0)
    load = [r[header.index('load_position_m')] for r in rows]
    assert load[-1] > 0.2  # positive up: the load rose
    png = tmp_path / 'hoist.png'
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and png.stat().st_size > 20_000
    out = capsys.readouterr().out
    for words in ('steady lifting speed', 'steady sheave speed', 'peak girder accel',
                  'energy-ledger residual'):
        assert words in out


def test_scenario_run_writes_cycle_figure(tmp_path):
    sc = tmp_path / 'short.yaml'
    sc.write_text("name: short\ncycles: 1\nphases:\n"
                  "  - {name: lift, motor: up, end: duration, duration_s: 1.0}\n"
                  "  - {name: hold, motor: 'off', end: duration, duration_s: 0.5}\n")
    assert main(['hoist', '--scenario', str(sc), '--out', str(tmp_path)]) == 0
    header, rows = _read(tmp_path / 'hoist.csv')
    assert (tmp_path / 'hoist_cycle.png').exists()
    # Ran until the scenario finished (1.5 s), in whole-second blocks.
    assert rows[-1][0] >= 1.5
    assert 0.0 in [r[header.index('phase_index')] for r in rows]


def test_bad_scenario_gives_a_one_line_error(tmp_path, capsys):
    sc = tmp_path / 'bad.yaml'
    sc.write_text('phases:\n  - {motor: sideways}\n')
    assert main(['hoist', '--scenario', str(sc), '--out', str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "motor = 'sideways' is not allowed" in err and 'Traceback' not in err
