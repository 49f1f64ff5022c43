"""The node's parameters as ROS declarations: a ParameterDescriptor per spec of :mod:`rollyaw_ros.app.parameters`
(description with unit, an IntegerRange or FloatingPointRange for numbers, the allowed strings in
``additional_constraints``, ``read_only`` for the start-up-only ones).
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.parameter import Parameter

from ..app.parameters import SPECS, defaults
from ..io.safe_yaml import ros_scalar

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
    overrides_as_doubles(node, DOUBLES)
    params = node.declare_parameters('', [(s.name, values[s.name], descriptor(s)) for s in SPECS])
    return {p.name: (list(p.value) if s.name == 'vessel_dirs' else p.value) for s, p in zip(SPECS, params)}


DOUBLES = frozenset(name for name, value in defaults().items() if isinstance(value, float))


def numbers_as_doubles(parameters: list[Parameter], doubles: frozenset[str] = DOUBLES) -> list[Parameter]:
    """``parameters`` with a number given for a double parameter (a name in ``doubles``) as that double.

    A whole number (``update_rate: 10`` in a params file, ``ros2 param set /rollyaw_node update_rate 10``) is
    rcl's INTEGER, and ``ros2 param set ... threshold 1e-3`` or a ``ros2 param load`` of a dumped ``1e-05`` is a
    STRING (ros2cli reads values as YAML 1.1, where an exponent without a decimal point is text): rclpy alone
    refuses both ("Wrong parameter type"), and at start-up the node would not start. A string is taken when rcl
    itself would read it, unquoted, as a number (:func:`rollyaw_ros.io.safe_yaml.ros_scalar`), as the replay
    reads the same file; any other string is still refused by its type. Applied at start-up
    (:func:`overrides_as_doubles`) and at run time (the nodes' pre-set-parameters callback).

    Parameters
    ----------
    parameters : list of rclpy.parameter.Parameter
        The parameters to set.
    doubles : frozenset of str
        The names of the double parameters (default: rollyaw_node's).

    Returns
    -------
    list of rclpy.parameter.Parameter
        The same, those converted.
    """
    out = []
    for p in parameters:
        value = None
        if p.name in doubles and p.type_ == Parameter.Type.INTEGER:
            value = float(p.value)
        elif p.name in doubles and p.type_ == Parameter.Type.STRING:
            number = ros_scalar(p.value.strip())
            if isinstance(number, (int, float)) and not isinstance(number, bool):
                value = float(number)
        out.append(Parameter(p.name, Parameter.Type.DOUBLE, value) if value is not None else p)
    return out


def overrides_as_doubles(node: Node, doubles: frozenset[str]) -> None:
    """The start-up overrides of ``node`` (``--params-file``, ``-p``) through :func:`numbers_as_doubles`.

    Call before declaring the parameters. rclpy keeps those overrides in ``Node._parameter_overrides`` (Jazzy; no
    public accessor): nothing is converted without it.

    Parameters
    ----------
    node : rclpy.node.Node
        The node, its parameters not yet declared.
    doubles : frozenset of str
        The names of its double parameters.
    """
    overrides = getattr(node, '_parameter_overrides', None)
    if isinstance(overrides, dict):
        overrides.update({p.name: p for p in numbers_as_doubles(list(overrides.values()), doubles)})


def add_callbacks(node: Node, validate: Callable[[list[Parameter]], Any],
                  apply: Callable[[list[Parameter]], None]) -> None:
    """The node's parameter callbacks: numbers as doubles, then ``validate`` and, once set, ``apply``.

    Parameters
    ----------
    node : rclpy.node.Node
        The node.
    validate : callable
        Its on-set callback (a SetParametersResult).
    apply : callable
        Its post-set callback.
    """
    node.add_pre_set_parameters_callback(numbers_as_doubles)
    node.add_on_set_parameters_callback(validate)
    node.add_post_set_parameters_callback(apply)
