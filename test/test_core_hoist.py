"""Hoist model physics: Kloss steady state, the paper's step start, energy ledger, scipy check."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st_
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from crane_ehs.core import hoist_kernel as hk
from crane_ehs.core.hoist import (
    JOINT_NAMES,
    HoistParams,
    HoistSimulator,
    make_rhs,
    rk4_stable_step_s,
    simulate,
)

pytestmark = pytest.mark.timeout(120)

PAPER = HoistParams.paper()  # the published model: no sheave friction


def kloss(slip, m_k=323.36, s_k=0.343):
    """Static Kloss formula, written out independently of the package."""
    return 2.0 * m_k / (slip / s_k + s_k / slip)


def motor_steady_torque(omega1, direction=1.0, amplitude=1.0):
    """Integrate only the motor's two equations (compiled code path) with the rotor held."""
    mo = PAPER.motor

    def f(t, y):
        return hk.motor_rhs(y[0], y[1], omega1, amplitude, direction, mo.m_k_n_m,
                            mo.omega_s_rad_per_s, float(mo.pole_pairs), mo.t_e_s)

    # 0.6 s is > 60 electromagnetic time constants T_e = 9.3 ms: transients are gone.
    sol = solve_ivp(f, (0.0, 0.6), [0.0, 0.0], method='LSODA', rtol=1e-10, atol=1e-8)
    return sol.y[0, -1]


@pytest.mark.parametrize('slip', [0.01, 0.055, 0.2, 0.343, 0.7, 1.0])
def test_kloss_steady_torque_forward(slip):
    omega1 = (1.0 - slip) * 314.15 / 3
    assert motor_steady_torque(omega1) == pytest.approx(kloss(slip), rel=1e-6)


def test_kloss_published_points():
    # Table 2: nominal slip 0.055 gives the nominal torque 101.05 N m; s = s_k gives M_k.
    assert motor_steady_torque((1 - 0.055) * 314.15 / 3) == pytest.approx(101.05, rel=2e-3)
    assert motor_steady_torque((1 - 0.343) * 314.15 / 3) == pytest.approx(323.36, rel=1e-6)
    # Above synchronous speed the machine generates (negative slip, negative torque).
    assert motor_steady_torque(1.05 * 314.15 / 3) == pytest.approx(kloss(-0.05), rel=1e-6)


@pytest.mark.parametrize('slip', [0.02, 0.343, 1.0, -0.04])
def test_reversed_phase_sequence_mirrors_the_torque_speed_curve(slip):
    # Lowering: M_rev(w) = -M_fwd(-w); at standstill the reversed motor pulls downward.
    omega1 = -(1.0 - slip) * 314.15 / 3
    assert motor_steady_torque(omega1, direction=-1.0) == pytest.approx(-kloss(slip), rel=1e-6)


@pytest.fixture(scope='module')
def paper_run():
    sim = HoistSimulator(PAPER)
    samples = sim.advance(10_000, 1e-3)
    return sim, samples


def _static_lift(params):
    """Steady lifting from statics: Kloss torque = load torque at the motor, solve the slip."""
    st, mo, dr = params.structure, params.motor, params.drive
    torque = st.m_load_kg * st.g_m_per_s2 / params.ropes.reeving_ratio * st.r_drum_m \
        / dr.gear_ratio
    # Small-slip branch of Kloss: s = s_k (M_k/M) (1 - sqrt(1 - (M/M_k)^2)).
    r = torque / mo.m_k_n_m
    slip = mo.s_k_frac * (1.0 - math.sqrt(1.0 - r * r)) / r
    omega1 = (1.0 - slip) * mo.omega_s_rad_per_s / mo.pole_pairs
    v = omega1 / dr.gear_ratio * st.r_drum_m / params.ropes.reeving_ratio
    return v, v / st.r_sheave_m


def test_step_start_lifts_at_the_static_speed(paper_run):
    _, s = paper_run
    v_expect, w4_expect = _static_lift(PAPER)
    late = s.t_s >= 8.0
    v = s.load_velocity_m_per_s[late].mean()
    w4 = s.sheave_velocity_rad_per_s[late].mean()
    assert 0.20 <= v <= 0.22
    assert v == pytest.approx(v_expect, rel=5e-3)
    assert w4 == pytest.approx(1.5, abs=0.05)
    assert w4 == pytest.approx(w4_expect, rel=5e-3)
    # The load left the ground: no ground force late, and it rose by about v * t.
    assert np.all(s.ground_force_n[s.t_s > 1.0] == 0.0)
    assert s.load_position_m[-1] > 0.9 * v_expect * 10.0


def test_girder_acceleration_peaks_near_two_and_decays(paper_run):
    _, s = paper_run
    a = np.abs(s.girder_acceleration_m_per_s2)
    early = a[s.t_s < 1.0].max()
    late = a[s.t_s > 8.0].max()
    assert 1.5 < early < 3.0
    assert late < 0.1 * early
    # Static girder deflection under the hanging load: c1 q1 = m2 g (only the load weighs).
    st = PAPER.structure
    q1_static = st.m_load_kg * st.g_m_per_s2 / st.c_girder_n_per_m
    assert s.girder_deflection_m[s.t_s > 8.0].mean() == pytest.approx(q1_static, rel=0.02)


def test_ropes_carry_tension_only(paper_run):
    _, s = paper_run
    st = PAPER.structure
    pos = {name: s.joint_position[:, i] for i, name in enumerate(JOINT_NAMES)}
    e1 = (-pos['bottom_block'] - st.r_sheave_m * pos['bottom_block_sheave'] - pos['drum_axle']
          + st.r_drum_m * pos['drum'])
    e2 = -pos['bottom_block'] + st.r_sheave_m * pos['bottom_block_sheave'] - pos['girder']
    for f, e in ((s.rope_force_1_n, e1), (s.rope_force_2_n, e2)):
        assert np.all(f >= 0.0)
        assert np.all(f[e <= 0.0] == 0.0)
    # Once lifting steadily, the two ropes share the load weight.
    late = s.t_s > 8.0
    total = (s.rope_force_1_n + s.rope_force_2_n)[late].mean()
    assert total == pytest.approx(st.m_load_kg * st.g_m_per_s2, rel=0.01)


def test_energy_ledger_closes_on_the_paper_run(paper_run):
    sim, s = paper_run
    led = sim.energy_ledger()
    st = PAPER.structure
    # Independent pieces: gravity from the final height, motor work by trapezoid quadrature.
    assert led['potential_gravity_j'] == pytest.approx(
        st.m_load_kg * st.g_m_per_s2 * s.load_position_m[-1], rel=1e-12)
    p = s.motor_torque_n_m * s.motor_speed_rad_per_s
    quad = np.trapezoid(np.r_[0.0, p], np.r_[0.0, s.t_s])
    assert led['motor_work_j'] == pytest.approx(quad, rel=1e-3)
    balance = led['delta_kinetic_j'] + led['delta_potential_j'] + led['dissipated_j'] \
        - led['rope_stiffness_work_j']
    assert led['motor_work_j'] == pytest.approx(balance, rel=0.01)
    assert abs(led['residual_j']) < 1e-6 * led['motor_work_j']
    for key, value in led.items():
        if key.startswith('dissipated_'):
            assert value >= -1e-9, key  # no damper creates energy
    assert led['dissipated_ground_j'] > 0.0 and led['dissipated_rope_1_j'] > 0.0


def test_rk4_agrees_with_radau():
    # Same model, scipy's implicit Radau IIA at rtol 1e-8: the first second covers the
    # slack-rope start, lift-off and the largest transients.
    fun, x0 = make_rhs(PAPER)
    n = 1000
    t_eval = np.arange(1, n + 1) * 1e-3
    ref = solve_ivp(fun, (0.0, 1.0), x0, method='Radau', rtol=1e-8, atol=1e-10,
                    t_eval=t_eval)
    assert ref.success
    s = HoistSimulator(PAPER).advance(n, 1e-3)
    mine = np.column_stack([s.joint_position, s.joint_velocity, s.motor_torque_n_m])
    theirs = np.column_stack([ref.y[hk.I_POS:hk.I_POS + 9].T, ref.y[hk.I_VEL:hk.I_VEL + 9].T,
                              ref.y[hk.I_MN]])
    rms_err = np.sqrt(np.mean((mine - theirs) ** 2, axis=0))
    rms_val = np.sqrt(np.mean(theirs ** 2, axis=0))
    # Stated tolerance: every state's RMS error below 1e-4 of its RMS value (measured: ~5e-6,
    # dominated by the force jumps when the ropes snap taut).
    assert np.all(rms_err <= 1e-4 * rms_val), rms_err / rms_val


def test_step_is_below_the_rk4_stability_limit():
    h = rk4_stable_step_s(PAPER)
    # docs/model.md item 10: real eigenvalues near -1.5e4 1/s, so RK4 needs h < ~1.9e-4 s.
    assert 1.7e-4 < h < 2.1e-4
    sim = HoistSimulator(PAPER)
    assert sim.max_step_s <= 0.9 * h + 1e-15
    assert 1e-3 / sim.substeps(1e-3) <= sim.max_step_s
    # Just beyond the limit the integration must blow up (the limit is real, not cosmetic).
    fast = PAPER.replace(**{'solver.max_step_s': 1.2 * h, 'solver.stability_safety_frac': 1.0})
    sim = HoistSimulator(fast)
    sim.max_step_s = 1.2 * h
    # (It is caught either as a non-finite state or as a nonsensical rope length.)
    with pytest.raises((RuntimeError, ValueError), match='non-finite|rope length'):
        sim.advance(2000, 1.2 * h)


def test_advance_chunking_does_not_change_the_result():
    a = HoistSimulator(PAPER).advance(600, 1e-3)
    sim = HoistSimulator(PAPER)
    parts = [sim.advance(k, 1e-3) for k in (1, 99, 200, 300)]
    b = np.concatenate([p.load_position_m for p in parts])
    np.testing.assert_array_equal(a.load_position_m, b)
    assert sim.t_s == pytest.approx(0.6)


def test_reading_b_damps_the_vibrations_within_three_seconds():
    # docs/model.md item 8: reading B's heavily damped ropes match the paper's "vibrations
    # stop after about 3 s"; reading A keeps ringing longer.
    def ringing(reading):
        s = simulate(PAPER.replace(**{'ropes.damping_reading': reading}), duration_s=4.0)
        a = np.abs(s.girder_acceleration_m_per_s2)
        return a[s.t_s > 3.0].max() / a.max()

    # "Stopped" read as: below 10 % of the start-up peak after 3 s.
    assert ringing('B') < 0.10
    assert ringing('A') > 2 * ringing('B')


def test_joint_arrays_match_named_series(paper_run):
    _, s = paper_run
    j = JOINT_NAMES.index
    np.testing.assert_array_equal(s.joint_position[:, j('load')], s.load_position_m)
    np.testing.assert_array_equal(s.joint_position[:, j('girder')], s.girder_deflection_m)
    np.testing.assert_array_equal(s.joint_velocity[:, j('bottom_block_sheave')],
                                  s.sheave_velocity_rad_per_s)
    st = PAPER.structure
    np.testing.assert_allclose(s.joint_effort[:, j('load')],
                               st.m_load_kg * s.load_acceleration_m_per_s2)
    cols = s.to_columns()
    assert next(iter(cols)) == 't_s'
    assert all(len(v) == len(s) for v in cols.values())


def test_rated_load_reproduces_the_published_speeds():
    # docs/model.md item 11: the paper's 0.208 m/s (Table 1) and omega_w = 1.47 1/s belong to
    # the rated 5 t load at the rated motor speed 98.96 rad/s (Table 2).
    s = simulate(PAPER.replace(**{'structure.m_load_kg': 5000.0}), duration_s=10.0)
    late = s.t_s > 8.0
    assert s.load_velocity_m_per_s[late].mean() == pytest.approx(0.208, abs=0.002)
    assert s.sheave_velocity_rad_per_s[late].mean() == pytest.approx(1.47, abs=0.01)
    assert s.motor_speed_rad_per_s[late].mean() == pytest.approx(98.96, rel=2e-3)
    assert s.motor_torque_n_m[late].mean() == pytest.approx(101.05, rel=0.02)


def test_ground_only_pushes(paper_run):
    _, s = paper_run
    st = PAPER.structure
    q2, v2, f = s.load_position_m, s.load_velocity_m_per_s, s.ground_force_n
    assert np.all(f >= 0.0)
    assert np.all(f[q2 >= 0.0] == 0.0)
    kelvin = -st.c_ground_n_per_m * q2 - st.b_ground_n_s_per_m * v2
    contact = q2 < 0.0
    np.testing.assert_allclose(f[contact], np.maximum(kelvin[contact], 0.0), rtol=1e-12,
                               atol=1e-9)
    # The clipping is exercised: at lift-off the damper would have pulled the load down.
    assert np.any(contact & (kelvin < 0.0))


@settings(max_examples=12, deadline=None)
@given(load_kg=st_.floats(300.0, 5000.0), reading=st_.sampled_from(['A', 'B']),
       law=st_.sampled_from(['paper', 'geometric']))
def test_no_energy_is_created_and_ropes_never_push(load_kg, reading, law):
    params = PAPER.replace(**{'structure.m_load_kg': load_kg, 'ropes.damping_reading': reading,
                              'ropes.length_law': law})
    sim = HoistSimulator(params)
    s = sim.advance(1500, 1e-3)
    assert np.all(np.isfinite(s.joint_position))
    assert s.rope_force_1_n.min() >= 0.0 and s.rope_force_2_n.min() >= 0.0
    led = sim.energy_ledger()
    for key, value in led.items():
        if key.startswith('dissipated_'):
            assert value >= -1e-9, key
    assert abs(led['residual_j']) < 1e-6 * led['motor_work_j']


def test_kernel_equals_plain_rk4_steps_bit_for_bit():
    """
    advance_kernel reuses the derivative it writes out at the end of a sample interval as the
    next interval's first RK4 stage. That is the same call on the same time and state, so the
    result must equal plain rk4_step sub-steps with the subnormal flush, bit for bit.
    """
    sim = HoistSimulator(HoistParams())           # default model: sheave friction included
    dt, n = 1e-3, 1500                            # the operating cycle's start: lift-off
    n_sub = sim.substeps(dt)
    x0, p, ctrl = sim._x.copy(), sim._p, sim._ctrl
    out_x, out_dx = np.empty((n, hk.N_STATE)), np.empty((n, hk.N_STATE))
    out_aux = np.empty((n, hk.N_AUX))
    x = x0.copy()
    k, status = hk.advance_kernel(x, 0.0, p, ctrl, n, dt, n_sub, 0, 0.0, out_x, out_dx,
                                  out_aux)
    assert (k, status) == (n, hk.ST_OK)
    ref = x0.copy()
    k1, k2, k3, k4, xt = (np.empty(hk.N_STATE) for _ in range(5))
    aux, dref = np.empty(hk.N_AUX), np.empty(hk.N_STATE)
    h = dt / n_sub
    for i in range(n):
        for j in range(n_sub):
            hk.rk4_step(i * dt + j * h, ref, h, p, ctrl, k1, k2, k3, k4, xt, aux)
        ref[(ref != 0.0) & (np.abs(ref) < hk.TINY)] = 0.0
        hk.rhs((i + 1) * dt, ref, p, ctrl, dref, aux)
        np.testing.assert_array_equal(out_x[i], ref)
        np.testing.assert_array_equal(out_dx[i], dref)
    assert np.abs(out_x[:, hk.I_VEL + hk.J_SHEAVE]).max() > 0.1   # the sheave really turned
