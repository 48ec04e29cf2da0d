"""The vectorised CDR encodings deserialise with rclpy to exactly the intended messages."""

import numpy as np
import pytest

pytest.importorskip('rclpy')

from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from crane_ehs import conversions  # noqa: E402
from crane_ehs.cdr import JointStateEncoder, encode_clock, encode_float64  # noqa: E402


@pytest.mark.parametrize('names,frame', [
    (['motor_rotor', 'clutch', 'gear_input', 'drum', 'girder', 'drum_axle', 'load',
      'bottom_block', 'bottom_block_sheave'], ''),
    (['a'], 'base_link'), (['ab', 'cde', 'f'], 'xy'), ([], ''),
])
def test_joint_state_matches_rclpy(names, frame):
    rng = np.random.default_rng(1)
    m, n = 7, len(names)
    t_ns = np.array([0, 1, 999_999_999, 1_000_000_000, 1_250_000_000, 3_600_000_000_001,
                     10**12], dtype=np.int64)
    pos, vel, eff = (rng.normal(size=(m, n)) for _ in range(3))
    enc = JointStateEncoder(names, frame)
    blobs = enc.encode(t_ns, pos, vel, eff)
    for i, blob in enumerate(blobs):
        ref = conversions.joint_state(0.0, names, pos[i], vel[i], eff[i], frame)
        ref.header.stamp = conversions.time_from_ns(int(t_ns[i]))
        assert len(blob) == len(serialize_message(ref))
        assert deserialize_message(blob, JointState) == ref


def test_float64_and_clock_match_rclpy():
    vals = np.array([0.0, -1.5, 1e-300, np.pi, 7.0e9])
    for v, blob in zip(vals, encode_float64(vals)):
        assert blob == serialize_message(Float64(data=float(v)))
    t_ns = np.array([0, 5, 2_000_000_001], dtype=np.int64)
    for t, blob in zip(t_ns, encode_clock(t_ns)):
        msg = Clock(clock=conversions.time_from_ns(int(t)))
        assert deserialize_message(blob, Clock) == msg
        assert blob == serialize_message(msg)
