"""
Generate examples/telemetry/crane_cycle.csv: one operating cycle of the paper's crane as a
crane's own logger might record it (50 Hz: time, bottom-sheave angle and rate, hook speed,
load height), from crane_ehs's hoist model with the default parameters.

    python examples/make_telemetry.py [OUT.csv]
"""

from pathlib import Path
import sys

import numpy as np

from crane_ehs.core.cycle import Scenario
from crane_ehs.core.hoist import JOINT_NAMES, HoistSimulator
from crane_ehs.resources import config_file

RATE_HZ = 50.0


def main(out: str) -> None:
    base = Scenario.from_yaml(config_file('scenarios/operating_cycle.yaml'))
    one = Scenario(name='one_cycle', phases=base.phases, cycles=1)
    sim = HoistSimulator(scenario=one)
    parts = []
    while sim.phase != 'idle':
        parts.append(sim.advance(1000, 1e-3))
    s = parts[0].concatenate(parts)
    step = int(round(1.0 / (RATE_HZ * 1e-3)))
    sel = slice(step - 1, None, step)
    bb = JOINT_NAMES.index('bottom_block')
    cols = {
        't_s': s.t_s[sel],
        'sheave_angle_rad': s.sheave_angle_rad[sel],
        'sheave_rate_rad_per_s': s.sheave_velocity_rad_per_s[sel],
        'hook_speed_m_per_s': s.joint_velocity[sel, bb],
        'load_position_m': s.load_position_m[sel],
    }
    arr = np.column_stack(list(cols.values()))
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(out, arr, delimiter=',', header=','.join(cols), comments='', fmt='%.6f')
    print(f'{out}: {arr.shape[0]} rows, {s.t_s[-1]:.1f} s')


if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else 'examples/telemetry/crane_cycle.csv')
