"""The ROS-free layers (core, analysis, bag) import with rclpy and every *_msgs unimportable."""

import subprocess
import sys

PROBE = r"""
import importlib, importlib.abc, pkgutil, sys

class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        root = name.split('.')[0]
        if root in ('rclpy', 'rosidl_runtime_py', 'rosbag2_py') or root.endswith('_msgs') \
                or root.endswith('_interfaces'):
            raise ImportError(f'blocked ROS import: {name}')
        return None

sys.meta_path.insert(0, Block())
import crane_ehs.core as pkg
names = [m.name for m in pkgutil.walk_packages(pkg.__path__, 'crane_ehs.core.')]
for n in names:
    importlib.import_module(n)
leaked = sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy' or m.endswith('_msgs'))
assert not leaked, leaked
print(len(names))
"""


def test_core_imports_without_ros():
    out = subprocess.run(
        [sys.executable, '-c', PROBE], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.strip().splitlines()[-1]) >= 1
