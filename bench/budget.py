"""
Speed of the sensor-node energy budget.

Target: a one-hour trace at 1 kHz (3.6 million samples) through :func:`run_budget` in under
1 s on one core. Also prints the cost of one streaming :meth:`SensorNodeBudget.step` call,
which the ROS node makes at 100 Hz - 1 kHz.

Usage::

    .venv/bin/python bench/budget.py [--hours 1.0] [--rate-hz 1000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from crane_ehs.core.budget import (
    SensorNodeBudget,
    SensorNodeParams,
    run_budget,
    synthetic_crane_trace,
)


def main() -> int:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument('--hours', type=float, default=1.0)
    ap.add_argument('--rate-hz', type=float, default=1000.0)
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--step-calls', type=int, default=200_000)
    args = ap.parse_args()

    t, p = synthetic_crane_trace(args.hours * 3600.0, 1.0 / args.rate_hz, seed=1)
    params = SensorNodeParams()
    t0 = time.perf_counter()
    run_budget(t[:10], p[:10], params)  # compile or load the cached kernel
    t_first = time.perf_counter() - t0

    times = []
    cpu = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        c0 = time.process_time()
        tr = run_budget(t, p, params)
        cpu.append(time.process_time() - c0)
        times.append(time.perf_counter() - t0)
    best = min(times)
    s = tr.summary()
    print(f'trace: {t.size:,} samples ({args.hours:g} h at {args.rate_hz:g} Hz), '
          f'{s["measurements_done"]} measurements, closure {s["closure_frac"]:.1e}')
    print(f'first call (compile/cache load): {t_first:.2f} s')
    print(f'run_budget: best {best:.3f} s of {args.repeat} '
          f'({t.size / best / 1e6:.2f} M samples/s); all: '
          + ', '.join(f'{x:.3f}' for x in times))
    print(f'run_budget CPU time (less sensitive to other load): best {min(cpu):.3f} s')

    b = SensorNodeBudget(params)
    dt = 1.0 / args.rate_hz
    n = args.step_calls
    pw = p[:n] if p.size >= n else np.resize(p, n)
    pw = [float(x) for x in pw]
    t0 = time.perf_counter()
    for x in pw:
        b.step(dt, x)
    el = time.perf_counter() - t0
    print(f'SensorNodeBudget.step: {el / n * 1e6:.2f} us per call ({n:,} calls)')
    load = os.getloadavg()
    print(f'load average: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
