"""
crane_ehs: an instrumented overhead crane, the piezoelectric motion energy harvester (M-EHS)
on its bottom block, and the energy budget of the sensor node that harvest powers.

Sub-packages
------------
core
    Physics and numerics (numpy/scipy/numba only; never ROS).
analysis
    Parameter sweeps, Lyapunov exponents, bifurcation diagrams, plots.
bag
    rosbag2-compatible MCAP writing and reading.
nodes
    Thin rclpy node shells over the cores.
"""

__version__ = '0.1.0'
