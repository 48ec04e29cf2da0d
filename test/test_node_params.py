"""
What ``ros2 param describe`` / ``ros2 param set`` would show: the parameter services of a
running node answer with the descriptions, units and ranges of the dataclass fields, and
refuse changes to read-only model parameters.
"""

import pytest

pytest.importorskip('rclpy')

from rcl_interfaces.srv import DescribeParameters, SetParameters  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from crane_ehs.core.ehs import EhsParams  # noqa: E402
from crane_ehs.core.params import describe  # noqa: E402
from crane_ehs.nodes import hoist_node as hn  # noqa: E402
from crane_ehs.nodes.config import HoistNodeConfig  # noqa: E402
from crane_ehs.nodes.ehs_node import EhsNode  # noqa: E402


def _call(graph, srv_type, name, request):
    client = graph.helper_node.create_client(srv_type, name)
    assert graph.spin_until(lambda: client.service_is_ready(), timeout_s=10.0), name
    future = client.call_async(request)
    assert graph.spin_until(future.done, timeout_s=10.0), name
    return future.result()


def _row(cls, name):
    return next(r for r in describe(cls) if r['name'] == name)


def test_describe_parameters_service_shows_units_and_ranges(graph):
    graph.add(hn.HoistNode, params={'real_time_factor': 2.0})
    graph.add(EhsNode)
    names = ['publish_rate_hz', 'block_size', 'model.structure.m_load_kg']
    got = _call(graph, DescribeParameters, '/crane/hoist_node/describe_parameters',
                DescribeParameters.Request(names=names)).descriptors
    assert [d.name for d in got] == names
    rate, block, mass = got
    row = _row(HoistNodeConfig, 'publish_rate_hz')
    assert rate.description == f"{row['description']} [Hz]"
    fr = rate.floating_point_range[0]
    assert (fr.from_value, fr.to_value) == (row['low'], row['high']) == (1.0, 20000.0)
    ir = block.integer_range[0]
    assert (ir.from_value, ir.to_value) == (1, 10000)
    assert mass.description.endswith('[kg]') and mass.read_only
    assert mass.additional_constraints == 'allowed: (0, inf)'
    assert not mass.floating_point_range  # half-open: stated in the constraints text
    (rz,) = _call(graph, DescribeParameters, '/crane/ehs_node/describe_parameters',
                   DescribeParameters.Request(names=['harvester.r_z_ohm'])).descriptors
    assert rz.description == f"{_row(EhsParams, 'r_z_ohm')['description']} [ohm]"


def test_read_only_model_parameter_cannot_be_set_at_run_time(graph):
    node = graph.add(EhsNode)
    before = node.get_parameter('harvester.r_z_ohm').value
    req = SetParameters.Request(parameters=[
        Parameter('harvester.r_z_ohm', value=before * 2).to_parameter_msg()])
    (result,) = _call(graph, SetParameters, '/crane/ehs_node/set_parameters', req).results
    assert not result.successful
    assert node.get_parameter('harvester.r_z_ohm').value == before
