"""
Benchmark of the streaming harvester API: real-time factor at 1 kHz sheave samples.

Per-push: one ``HarvesterStream.push`` call per sample (the node's path); per-block: one
``push_block`` call over the whole record. Targets: >= 500x and >= 20 000x real time.

    .venv/bin/python bench/ehs_stream.py [--seconds S] [--rate-hz F]
"""

import argparse
import os
import time

import numpy as np

from crane_ehs.core.ehs import HarvesterStream


def _load():
    return ', '.join(f'{v:.2f}' for v in os.getloadavg())


def _keep(slot, wall, cpu):
    slot[0] = min(slot[0], wall)
    slot[1] = min(slot[1], cpu)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument('--seconds', type=float, default=60.0, help='simulated seconds (default 60)')
    ap.add_argument('--rate-hz', type=float, default=1000.0, help='sample rate (default 1000)')
    ap.add_argument('--repeats', type=int, default=5, help='best of N (default 5)')
    args = ap.parse_args()
    dt = 1.0 / args.rate_hz
    t = np.arange(0.0, args.seconds, dt)
    w = 1.47 + 0.1 * np.sin(0.5 * t)  # a sheave near the rated speed, slowly varying
    a = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * dt)])
    print(f'{t.size} samples at {args.rate_hz:g} Hz = {args.seconds:g} s; load before: {_load()}')
    HarvesterStream().push_block(t[:10], a[:10], w[:10])  # compile / load cache
    # Best of N, on wall-clock and on this thread's CPU time (the machine is shared: CPU
    # time leaves out the slices other processes take).
    best = {'push': [float('inf')] * 2, 'push_block': [float('inf')] * 2}
    tl, al, wl = t.tolist(), a.tolist(), w.tolist()
    for _ in range(args.repeats):
        h = HarvesterStream()
        t0, c0 = time.perf_counter(), time.thread_time()
        for i in range(len(tl)):
            h.push(tl[i], al[i], wl[i])
        _keep(best['push'], time.perf_counter() - t0, time.thread_time() - c0)
        e_push = h.energy_j
        h = HarvesterStream()
        t0, c0 = time.perf_counter(), time.thread_time()
        h.push_block(t, a, w)
        _keep(best['push_block'], time.perf_counter() - t0, time.thread_time() - c0)
        assert h.energy_j == e_push  # same answer either way
    n = t.size
    for name, target in (('push', 500), ('push_block', 20_000)):
        wall, cpu = best[name]
        print(f'{name:11s} {wall / n * 1e9:6.0f} ns/sample wall -> {args.seconds / wall:8,.0f} x '
              f'real time; CPU time {cpu / n * 1e9:6.0f} ns -> {args.seconds / cpu:8,.0f} x '
              f'(target {target:,} x)')
    print(f'harvested energy over the record: {e_push * 1e6:.1f} uJ; load after: {_load()}')


if __name__ == '__main__':
    main()
