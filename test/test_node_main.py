"""The standard ``main()`` (run_node): Ctrl-C racing a message take ends with 0, errors do not."""

import pytest

pytest.importorskip('rclpy')

import rclpy  # noqa: E402
from rclpy.node import Node  # noqa: E402

from crane_ehs.nodes.common import run_node  # noqa: E402


class _Probe(Node):
    def __init__(self, node_name: str = 'main_probe', **kwargs):
        super().__init__(node_name, **kwargs)


def _shutdown_then_fail(node):
    # What rclpy does on Ctrl-C: the signal handler shuts the context down while the executor
    # is taking a message, and the take raises.
    rclpy.try_shutdown()
    raise RuntimeError("Unable to convert call argument '0' to Python object")


def _fail(node):
    raise RuntimeError('a real failure while running')


def test_ctrl_c_during_a_take_exits_0():
    assert run_node(_Probe, ['--ros-args'], spin=_shutdown_then_fail) == 0
    assert not rclpy.ok()


def test_a_runtime_error_while_running_is_not_swallowed():
    with pytest.raises(RuntimeError, match='real failure'):
        run_node(_Probe, ['--ros-args'], spin=_fail)
    assert not rclpy.ok()  # still cleaned up


def _busy_python_until_shutdown(node):
    # Ctrl-C while the main thread runs Python (here: building rclpy Tasks, where a
    # KeyboardInterrupt half-way through __init__ leaves an object whose __del__ prints a
    # traceback at exit). The context must shut down, and no KeyboardInterrupt reach this code.
    import os
    import signal
    import time

    from rclpy.task import Task

    os.kill(os.getpid(), signal.SIGINT)
    deadline = time.monotonic() + 10.0
    while node.context.ok() and time.monotonic() < deadline:
        Task(lambda: None)
    node.interrupted_in_python = False
    assert not node.context.ok(), 'Ctrl-C did not shut the context down'


def test_ctrl_c_shuts_down_without_raising_in_python_code():
    import signal

    made = []

    class Probe(_Probe):
        def __init__(self, node_name: str = 'main_probe_sigint', **kwargs):
            super().__init__(node_name, **kwargs)
            self.interrupted_in_python = True
            made.append(self)

    assert run_node(Probe, ['--ros-args'], spin=_busy_python_until_shutdown) == 0
    assert made and made[0].interrupted_in_python is False   # the loop ran to its end
    assert not rclpy.ok()
    # Python's own Ctrl-C behaviour is back once the node is done.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_second_ctrl_c_breaks_off_a_long_finish():
    import os
    import signal
    import time

    state = {}

    class Slow(_Probe):
        def __init__(self, node_name: str = 'main_probe_finish', **kwargs):
            super().__init__(node_name, **kwargs)

        def finish(self):
            # The first Ctrl-C ended the spin; a second one must not be swallowed.
            state['finish_started'] = True
            os.kill(os.getpid(), signal.SIGINT)
            deadline = time.monotonic() + 5.0
            while time.monotonic() < deadline:
                pass
            state['finish_completed'] = True   # not reached when the interrupt lands

    def spin(node):
        os.kill(os.getpid(), signal.SIGINT)
        deadline = time.monotonic() + 10.0
        while node.context.ok() and time.monotonic() < deadline:
            time.sleep(0.01)

    with pytest.raises(KeyboardInterrupt):
        run_node(Slow, ['--ros-args'], spin=spin)
    assert state.get('finish_started') and not state.get('finish_completed')
    assert not rclpy.ok()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
