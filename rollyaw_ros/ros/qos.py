"""The node's QoS profiles and how an integrator overrides them.

Every subscription and publisher of rollyaw_node is created with ``QoSOverridingOptions``: rclpy declares
read-only parameters ``qos_overrides.<resolved topic>.<subscription|publisher>.<policy>`` for ``history``,
``depth``, ``reliability`` and ``durability``, with the defaults below as their values; setting them at
startup (``--ros-args -p`` or a params file) changes the profile, for example a best-effort ``wave/*``
publisher is matched by::

    qos_overrides./wave/frequency.subscription.reliability: best_effort

(docs/node.md, *QoS*). The topic in the name is the resolved one, namespace and remapping applied.
"""
from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.qos_overriding_options import QoSOverridingOptions, QoSPolicyKind

INPUT = QoSProfile(depth=10)                                      # reliable, volatile, keep last 10
IMU = qos_profile_sensor_data                                     # best effort, volatile, keep last 5
OUTPUT = QoSProfile(depth=10)                                     # reliable, volatile, keep last 10
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)  # the last value for late joiners
POLICIES = (QoSPolicyKind.HISTORY, QoSPolicyKind.DEPTH, QoSPolicyKind.RELIABILITY, QoSPolicyKind.DURABILITY)


def overridable() -> QoSOverridingOptions:
    """QoSOverridingOptions that expose :data:`POLICIES` as ``qos_overrides.*`` parameters."""
    return QoSOverridingOptions(policy_kinds=POLICIES)


def no_default_events() -> PublisherEventCallbacks:
    """Publisher event callbacks without rclpy's default incompatible-QoS / incompatible-type handlers.

    The node's outputs use these: a subscriber whose QoS cannot match is warned by its own (subscription
    side) handler, and each handler is one more entity the executor's wait set scans on every message
    (10 fewer here: measured in bench/bench_node.py). The input subscriptions keep theirs: the node warns
    when a publisher it cannot hear appears.
    """
    return PublisherEventCallbacks(use_default_callbacks=False)


def copy(profile: QoSProfile) -> QoSProfile:
    """A fresh copy of ``profile`` (rclpy applies overrides to the profile object it is given).

    Parameters
    ----------
    profile : rclpy.qos.QoSProfile
        The profile to copy (history, depth, reliability, durability).

    Returns
    -------
    rclpy.qos.QoSProfile
        A new profile with the same four policies.
    """
    return QoSProfile(history=profile.history, depth=profile.depth, reliability=profile.reliability,
                      durability=profile.durability)
