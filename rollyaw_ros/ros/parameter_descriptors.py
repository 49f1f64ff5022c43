"""The node's parameters as ROS declarations: a ParameterDescriptor per spec of :mod:`rollyaw_ros.app.parameters`
(description with unit, an IntegerRange or FloatingPointRange for numbers, the allowed strings in
``additional_constraints``, ``read_only`` for the start-up-only ones).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

from ..app.parameters import SPECS, defaults

if TYPE_CHECKING:
    from rclpy.node import Node

    from ..app.parameters import Spec


def descriptor(spec: Spec) -> ParameterDescriptor:
    """The ParameterDescriptor of a spec (description with unit; range or allowed values; read-only).

    Parameters
    ----------
    spec : rollyaw_ros.app.parameters.Spec
        One parameter's specification (unit, range or choices, read-only).

    Returns
    -------
    rcl_interfaces.msg.ParameterDescriptor
        Its ROS declaration.
    """
    unit = f' [{spec.unit}]' if spec.unit not in ('-', 'file', 'dirs') else ''
    d = ParameterDescriptor(description=spec.description + unit, read_only=spec.read_only)
    if spec.lo is not None and isinstance(spec.default, int):
        d.integer_range = [IntegerRange(from_value=int(spec.lo), to_value=int(spec.hi), step=1)]
    elif spec.lo is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.lo), to_value=float(spec.hi),
                                                     step=0.0)]
    if spec.choices:
        d.additional_constraints = 'one of: ' + ', '.join(spec.choices)
    return d


def declare(node: Node) -> dict[str, Any]:
    """Declare every parameter on ``node`` (overrides from --params-file apply); returns {name: value}.

    Parameters
    ----------
    node : rclpy.node.Node
        The node to declare them on.

    Returns
    -------
    dict
        {parameter name: its value after overrides} (``vessel_dirs`` as a list), in the parameters' units.
    """
    values = defaults()
    params = node.declare_parameters('', [(s.name, values[s.name], descriptor(s)) for s in SPECS])
    return {p.name: (list(p.value) if s.name == 'vessel_dirs' else p.value) for s, p in zip(SPECS, params)}
