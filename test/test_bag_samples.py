"""Sample messages of every type the project publishes, shared by the bag tests (no tests)."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import BatteryState, Imu, JointState
from std_msgs.msg import Float64, Header

TYPES = {
    '/crane/joint_states': 'sensor_msgs/msg/JointState',
    '/crane/ehs/power': 'std_msgs/msg/Float64',
    '/crane/sensor_node/battery': 'sensor_msgs/msg/BatteryState',
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/crane/sensor_node/imu': 'sensor_msgs/msg/Imu',
    '/crane/sensor_node/accel': 'geometry_msgs/msg/AccelStamped',
}


def _header(t_ns: int) -> Header:
    return Header(stamp=Time(sec=t_ns // 10**9, nanosec=t_ns % 10**9), frame_id='bottom_block')


def make(topic: str, i: int, t_ns: int):
    """
    Message number ``i`` on ``topic``, with content that differs from message to message.

    float32 fields get values float32 represents exactly, so equality survives the roundtrip.
    """
    x = 0.25 * i + 0.125
    if topic == '/crane/joint_states':
        return JointState(header=_header(t_ns), name=['drum', 'bottom_block_sheave'],
                          position=[x, -x], velocity=[1.5 * x, 2.0], effort=[10.0 * x, 0.0])
    if topic == '/crane/ehs/power':
        return Float64(data=1e-5 * x)
    if topic == '/crane/sensor_node/battery':
        return BatteryState(header=_header(t_ns), voltage=3.0 + i / 64, charge=0.5 * x,
                            percentage=min(1.0, i / 8), power_supply_status=1,
                            present=True, cell_voltage=[3.0, 3.125], location='hook')
    if topic == '/clock':
        return Clock(clock=Time(sec=t_ns // 10**9, nanosec=t_ns % 10**9))
    if topic == '/diagnostics':
        status = DiagnosticStatus(level=bytes([i % 3]), name=f'ehs_node {i}', message='ok',
                                  hardware_id='m-ehs',
                                  values=[KeyValue(key='rtf', value=f'{x:.3f}')])
        return DiagnosticArray(header=_header(t_ns), status=[status])
    if topic == '/crane/sensor_node/imu':
        m = Imu(header=_header(t_ns))
        m.orientation.w = 1.0
        m.linear_acceleration.z = 9.81 + x
        m.angular_velocity.x = -x
        m.linear_acceleration_covariance[0] = 0.01
        return m
    if topic == '/crane/sensor_node/accel':
        m = AccelStamped(header=_header(t_ns))
        m.accel.linear.z = x
        m.accel.angular.y = -2 * x
        return m
    raise KeyError(topic)


def schedule(n_per_topic: int = 6, dt_ns: int = 7_000_000, t0_ns: int = 5 * 10**9):
    """(topic, i, log_time_ns) interleaved over all topics, strictly increasing log time."""
    out = []
    t = t0_ns
    for i in range(n_per_topic):
        for topic in TYPES:
            out.append((topic, i, t))
            t += dt_ns
    return out
