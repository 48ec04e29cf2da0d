"""The ``crane-ehs sweep`` command: files, columns, units and error messages."""

import csv

import numpy as np
import pytest

from crane_ehs.cli import main

FAST = ['--transient-periods', '10', '--average-periods', '10', '--no-progress']


def _read(path):
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_rms_writes_curves_with_unit_columns(tmp_path, capsys):
    rc = main(['sweep', 'rms', '--l-e', '0.01,0.07', '--omega-w', '1.0:1.5:0.25',
               '--out', str(tmp_path), *FAST])
    assert rc == 0
    d = _read(tmp_path / 'rms.csv')
    for col in ('l_e_m', 'omega_w_rad_per_s', 'omega_rad_per_s', 'u_rms_v', 'u_peak_v',
                'power_mean_w', 'lyapunov_per_s', 'poincare_points'):
        assert col in d
    np.testing.assert_allclose(d['omega_w_rad_per_s'], np.tile([1.0, 1.25, 1.5], 2))
    np.testing.assert_allclose(d['l_e_m'], np.repeat([0.01, 0.07], 3))
    np.testing.assert_allclose(d['omega_rad_per_s'], 10.0 * d['omega_w_rad_per_s'])
    # Mean power is the mean of u^2/R_Z: the RMS voltage squared over R_Z.
    np.testing.assert_allclose(d['power_mean_w'], d['u_rms_v'] ** 2 / 1.1e6, rtol=1e-8)
    assert np.all(d['u_peak_v'] >= d['u_rms_v']) and np.all(d['u_rms_v'] > 0)
    assert (tmp_path / 'rms.png').stat().st_size > 10_000
    assert 'points/s' in capsys.readouterr().out


def test_lyapunov_map_grid_and_ranges(tmp_path):
    rc = main(['sweep', 'lyapunov', '--grid', '3x4', '--l-e', '0.01:0.07', '--omega',
               '10:25', '--out', str(tmp_path), '--lyapunov-method', 'benettin', *FAST])
    assert rc == 0
    z = np.load(tmp_path / 'lyapunov.npz')
    np.testing.assert_allclose(z['l_e_m'], [0.01, 0.04, 0.07])
    np.testing.assert_allclose(z['omega_rad_per_s'], [10.0, 15.0, 20.0, 25.0])
    assert z['lyapunov_per_s'].shape == (3, 4) and np.all(np.isfinite(z['lyapunov_per_s']))
    assert (tmp_path / 'lyapunov.png').exists() and (tmp_path / 'lyapunov_u_rms.png').exists()


def test_bifurcation_portrait_and_table(tmp_path, capsys):
    assert main(['sweep', 'bifurcation', '--l-e', '0.07', '--omega-w', '1.4:1.5:0.05',
                 '--keep', '5', '--out', str(tmp_path), *FAST]) == 0
    z = np.load(tmp_path / 'bifurcation_le70mm_points.npz')
    assert z['poincare_x_m'].shape == (3, 5)
    assert main(['sweep', 'portrait', '--l-e', '0.07', '--omega-w', '1.47', '--periods', '2',
                 '--poincare-periods', '5', '--out', str(tmp_path), *FAST]) == 0
    d = _read(tmp_path / 'portrait_le70mm_w1.47.csv')
    assert d['t_s'].size == 2 * 100 + 1
    assert main(['sweep', 'table', '--out', str(tmp_path), *FAST]) == 0
    out = capsys.readouterr().out
    assert out.count('\n| 0.0') == 8  # the eight named points
    assert (tmp_path / 'named_points.csv').exists()


@pytest.mark.parametrize(('argv', 'message'), [
    (['rms', '--omega-w', '3:1:0.1'], "--omega-w = '3:1:0.1': need finite values"),
    (['rms', '--l-e', 'abc'], "--l-e = 'abc': expected comma-separated numbers"),
    (['rms', '--l-e', '-0.01'], 'l_e_m = -0.01 is out of range'),
    (['lyapunov', '--grid', '5by5'], "--grid = '5by5': expected NxM"),
    (['rms', '--steps-per-period', '2'], 'steps_per_period = 2 is out of range'),
    (['rms', '--scheduler', 'nowhere'], "scheduler = 'nowhere' is not allowed"),
])
def test_bad_arguments_exit_2_with_a_clear_message(tmp_path, capsys, argv, message):
    assert main(['sweep', *argv, '--out', str(tmp_path), *FAST]) == 2
    assert message in capsys.readouterr().err
