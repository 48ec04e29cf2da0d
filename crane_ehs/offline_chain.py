"""
The offline chain's loop: hoist → harvester → sensor budget → bag, a block of samples at a time.

:class:`crane_ehs.simulation.OfflineRun` builds the models and the bag and calls
:func:`run_chain`. Every stage takes the whole block in one compiled call
(:meth:`HoistSimulator.advance`, :meth:`HarvesterStream.push_block`,
:meth:`SensorNodeBudget.step_block`), each documented to give the same samples as one call a
sample. The recorded samples of ten blocks are encoded at once (:mod:`crane_ehs.cdr`) and
written with :meth:`BagWriter.write_rows`, which writes the bytes single
:meth:`BagWriter.write` calls would; the few sparse messages (battery, diagnostics,
measurements) go in between at their sample's time. Nothing accumulates beyond that except
the bag's chunk index, so the cost of a sim second and the memory in use do not grow with
the length of the run.

:class:`PartTimes` keeps the wall time of each stage, so a benchmark can say where it goes.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, Callable

import numpy as np

__all__ = ['PartTimes', 'run_chain', 'stamp']

_IMU = '/crane/sensor_node/hook_acceleration'
_BATTERY = '/crane/sensor_node/battery'
_DIAG = '/diagnostics'
# Blocks whose recorded messages are written to the bag in one call (the bag then trails
# the chain by at most this many blocks, ~10 s of sim time; the file is the same).
_WRITE_EVERY = 10


@dataclasses.dataclass
class PartTimes:
    """
    Wall time [s] spent in each stage of an offline run, and the CPU time of this process
    over the same spans (``cpu``, same keys: on a shared machine it leaves out the time spent
    waiting for a core).

    ``bag_s`` covers encoding and writing the recorded messages (and building the sparse
    ones); ``glue_s`` is the rest of the loop: slicing, differences, timers, progress.
    """

    hoist_s: float = 0.0
    harvester_s: float = 0.0
    budget_s: float = 0.0
    bag_s: float = 0.0
    total_s: float = 0.0
    cpu: dict[str, float] = dataclasses.field(default_factory=lambda: dict.fromkeys(
        ('hoist_s', 'harvester_s', 'budget_s', 'bag_s', 'total_s'), 0.0))

    @property
    def glue_s(self) -> float:
        """Loop time outside the four stages [s]."""
        return self.total_s - self.hoist_s - self.harvester_s - self.budget_s - self.bag_s

    def to_dict(self) -> dict[str, Any]:
        """The stages and the glue [s], wall and CPU."""
        c = self.cpu
        glue = c['total_s'] - c['hoist_s'] - c['harvester_s'] - c['budget_s'] - c['bag_s']
        wall = {k: v for k, v in dataclasses.asdict(self).items() if k != 'cpu'}
        return {**wall, 'glue_s': self.glue_s, 'cpu': {**c, 'glue_s': glue}}

    def add(self, part: str, start: tuple[float, float]) -> tuple[float, float]:
        """Charge the time since ``start`` (a :func:`stamp`) to ``part``; return now."""
        now = stamp()
        setattr(self, part, getattr(self, part) + now[0] - start[0])
        self.cpu[part] += now[1] - start[1]
        return now


def stamp() -> tuple[float, float]:
    """``(wall, process CPU)`` clocks now [s]."""
    return time.perf_counter(), time.process_time()


def _due(t_s: np.ndarray, next_s: float, period_s: float) -> tuple[list[int], float]:
    """
    Indices at which a periodic timer fires within the block, and its next due time.

    The same samples as testing ``t >= next_s`` at every sample and then setting
    ``next_s = t + period_s``: ``t_s`` increases, so each test is a search.
    """
    out = []
    k = int(np.searchsorted(t_s, next_s, side='left'))
    while k < t_s.shape[0]:
        out.append(k)
        next_s = float(t_s[k]) + period_s
        k = int(np.searchsorted(t_s, next_s, side='left'))
    return out, next_s


def _budget_status(r: dict[str, np.ndarray], k: int) -> dict[str, Any]:
    """The sensor node's diagnostics status from :meth:`SensorNodeBudget.step_block` output."""
    on = bool(r['output_enabled'][k])
    return {
        'name': 'sensor_node: energy budget',
        'level': 0 if on else 1,
        'message': 'powered' if on else 'output disabled (low storage)',
        'values': {'storage_voltage_v': float(r['storage_voltage_v'][k]),
                   'measurements_done': int(r['measurements_done'][k]),
                   'measurements_missed': int(r['measurements_missed'][k])},
    }


def run_chain(cfg: Any, bag: Any, hoist: Any, harvester: Any, budget: Any, *,
              total_n: int | None, block_n: int, record_every: int,
              progress: Callable[[float], None] | None = None,
              stop: Callable[[], str | None] | None = None,
              times: PartTimes | None = None) -> tuple[int, float, str | None]:
    """
    Advance the chain to the end and write every message to ``bag``.

    Parameters
    ----------
    cfg : ChainConfig
        Node settings (joint, angle mapping, battery and diagnostics periods) and the sensor
        parameters.
    bag : BagWriter
        Open, with the chain's topics added.
    hoist, harvester, budget : HoistSimulator, HarvesterStream, SensorNodeBudget
        At their initial state.
    total_n : int or None
        Samples to run; ``None``: stop with the first sample of the scenario's final idle
        phase, as hoist_node does.
    block_n : int
        Samples per block. Part of the result: within one ``advance`` call the hoist's
        sample times are ``t0 + k dt``, so another split rounds them differently, which the
        bistable harvester amplifies (docs/offline.md).
    record_every : int
        Record every n-th sample of the high-rate streams (counted from the run's start).
    progress : callable, optional
        Called with the sim time [s] after each block.
    stop : callable, optional
        Checked before each block: a reason to stop (``'SIGTERM'``) or ``None``.
    times : PartTimes, optional
        Filled with the wall and CPU time of each stage.

    Returns
    -------
    (samples, peak_power_w, stopped_by) : (int, float, str or None)
        ``stopped_by`` is what ``stop`` returned, ``None`` for a run to its end. Everything
        computed is in the bag, also when the run stops on an error.
    """
    from crane_ehs.cdr import JointStateEncoder
    from crane_ehs.core.hoist import JOINT_NAMES

    pt = times if times is not None else PartTimes()
    start = stamp()
    enc = JointStateEncoder(JOINT_NAMES)
    pending = _Pending()
    try:
        return _loop(cfg, bag, hoist, harvester, budget, total_n, block_n, record_every,
                     progress, stop, pt, pending, enc)
    finally:
        # Whatever was computed goes into the bag, also when the run stops on an error --
        # unless the error came from inside a write (the bag then stays unfinished).
        if not bag.write_interrupted:
            c = stamp()
            pending.write(bag, enc)
            pt.add('bag_s', c)
        pt.add('total_s', start)


def _loop(cfg, bag, hoist, harvester, budget, total_n, block_n, record_every, progress, stop,
          pt, pending, enc) -> tuple[int, float, str | None]:
    from crane_ehs import conversions
    from crane_ehs.core.hoist import JOINT_NAMES

    dt = 1.0 / cfg.hoist_node.publish_rate_hz
    last_phase = hoist.final_phase_index  # not None when total_n is None (ChainConfig)
    joint = JOINT_NAMES.index(cfg.ehs_node.joint_name)
    hook = JOINT_NAMES.index(cfg.sensor_node.hook_joint)
    scale, off = cfg.ehs_node.angle_scale, cfg.ehs_node.angle_offset_rad
    batt_period = cfg.sensor_node.battery_period_s
    diag_period = cfg.sensor_node.diagnostics_period_s
    peak_w = 0.0
    e_prev = 0.0
    hook_v_prev = None
    done_prev = 0
    next_batt = 0.0
    next_diag = diag_period
    done_n = 0
    while (done_n < total_n) if total_n is not None else (hoist.phase_index < last_phase):
        if stop is not None and (why := stop()):
            return done_n, peak_w, why
        n = block_n if total_n is None else min(block_n, total_n - done_n)
        c = stamp()
        s = hoist.advance(n, dt)
        pt.add('hoist_s', c)
        if total_n is None:
            idle = np.flatnonzero(s.phase_index == last_phase)
            if idle.size:
                n = int(idle[0]) + 1
                s = s.head(n)
        t_s = s.t_s
        angle = scale * s.joint_position[:, joint] + off
        rate = scale * s.joint_velocity[:, joint]
        c = stamp()
        u, p, e = harvester.push_block(t_s, angle, rate)
        pt.add('harvester_s', c)
        peak_w = max(peak_w, float(np.max(p)))
        de = np.diff(e, prepend=e_prev)
        e_prev = float(e[-1])
        pin = de / dt
        c = stamp()
        r = budget.step_block(dt, pin)
        pt.add('budget_s', c)
        hook_v = s.joint_velocity[:, hook]
        t_ns = np.round(t_s * 1e9).astype(np.int64)
        done = np.diff(r['measurements_done'], prepend=done_prev)
        done_prev = int(r['measurements_done'][-1])
        made = np.flatnonzero(done).tolist()
        batt_k, next_batt = _due(t_s, next_batt, batt_period) if t_s[-1] >= next_batt \
            else ([], next_batt)
        diag_k, next_diag = _due(t_s, next_diag, diag_period) if t_s[-1] >= next_diag \
            else ([], next_diag)
        sel = slice((-done_n) % record_every, n, record_every)
        ts = t_ns[sel]
        c = stamp()
        # (t_ns, topic, message): measurements first, then the timers in sample order
        # (battery before diagnostics at one sample), sorted stably by time.
        sparse: list[tuple[int, str, bytes]] = []
        if made:
            hv = np.concatenate(([hook_v_prev if hook_v_prev is not None else hook_v[0]],
                                 hook_v))
            for k in made:
                a = (hv[k + 1] - hv[k]) / dt
                tk_ns = int(t_ns[k])
                sparse += [(tk_ns, _IMU, conversions.hook_imu_cdr(tk_ns, a))] * int(done[k])
        # Battery and diagnostics once a second for hours: serialized straight from the
        # values (conversions.*_cdr, the bytes rclpy writes for the same messages).
        for k, kind in sorted([(k, 0) for k in batt_k] + [(k, 1) for k in diag_k]):
            tk_ns = int(t_ns[k])
            if kind == 0:
                sparse.append((tk_ns, _BATTERY, conversions.battery_from_storage_cdr(
                    tk_ns, cfg.sensor, voltage_v=float(r['storage_voltage_v'][k]),
                    soc_frac=float(r['soc_frac'][k]), charging=bool(r['charging'][k]),
                    output_enabled=bool(r['output_enabled'][k]), v_max_v=budget.v_max_v,
                    current_a=float(r['terminal_current_a'][k]))))
            else:
                sparse.append((tk_ns, _DIAG,
                               conversions.diagnostic_array_cdr(tk_ns, [_budget_status(r, k)])))
        sparse.sort(key=lambda x: x[0])
        # A sparse message goes before the first recorded row at or after its time, so log
        # time never decreases.
        rows = np.searchsorted(ts, [x[0] for x in sparse], side='left').tolist()
        pending.add(ts, (s.joint_position[sel], s.joint_velocity[sel], s.joint_effort[sel],
                         u[sel], p[sel], e[sel]),
                    [(i, topic, msg, tn)
                     for i, (tn, topic, msg) in zip(rows, sparse)])
        if pending.blocks >= _WRITE_EVERY:
            pending.write(bag, enc)
        pt.add('bag_s', c)
        hook_v_prev = float(hook_v[-1])
        done_n += n
        if progress:
            progress(done_n * dt)
    return done_n, peak_w, None


class _Pending:
    """Recorded rows and sparse messages of the last few blocks, written in one call."""

    def __init__(self) -> None:
        self.blocks = 0
        self._ts: list[np.ndarray] = []
        self._cols: list[tuple[np.ndarray, ...]] = []
        self._extra: list[tuple[int, str, bytes, int]] = []
        self._rows = 0

    def add(self, ts: np.ndarray, cols: tuple[np.ndarray, ...], extra: list) -> None:
        self._extra += [(self._rows + i, topic, data, tn) for i, topic, data, tn in extra]
        self._ts.append(ts)
        self._cols.append(cols)
        self._rows += ts.shape[0]
        self.blocks += 1

    def write(self, bag: Any, enc: Any) -> None:
        from crane_ehs.cdr import clock_block, float64_block

        if not self.blocks:
            return
        ts = np.concatenate(self._ts)
        pos, vel, eff, u, p, e = (np.concatenate(c) for c in zip(*self._cols))
        bag.write_rows(ts, [('/clock', clock_block(ts)),
                            ('/crane/joint_states', enc.encode_block(ts, pos, vel, eff)),
                            ('/crane/ehs/voltage', float64_block(u)),
                            ('/crane/ehs/power', float64_block(p)),
                            ('/crane/ehs/energy', float64_block(e))], self._extra)
        self.__init__()
