"""Shared test configuration: the launch-free ROS harness fixtures."""

pytest_plugins = ['crane_ehs.testing']
