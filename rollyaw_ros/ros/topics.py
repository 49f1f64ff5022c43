"""The node's topics in one place: every output (message type, name, default QoS), the inputs that carry one
Float64-like value each, and the layouts of the PointCloud2 table topics (README, *Topics*; docs/node.md).
"""
from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, PointCloud2
from std_msgs.msg import Bool, Float64, Float64MultiArray

from ..app.guidance_flow import GUIDANCE_FIELDS
from ..app.published_forecast import FORECAST_FIELDS
from ..app.quiet_flow import QUIESCENCE_FIELDS
from ..app.sea_estimate_worker import ESTIMATE_FIELDS
from ..app.sea_model import SEA_STATISTICS_FIELDS
from ..app.self_calibration import CALIBRATION_FIELDS
from . import qos
from .convert import RAO_FIELDS

# key -> (message type, topic, default QoS profile)
OUTPUTS = {'state': (Imu, 'rollyaw/state', qos.OUTPUT),
           'forecast': (PointCloud2, 'rollyaw/forecast', qos.OUTPUT),
           'rao': (PointCloud2, 'rollyaw/rao', qos.LATCHED),
           'resonance': (Bool, 'rollyaw/resonance', qos.LATCHED),
           'sea_statistics': (PointCloud2, 'rollyaw/sea_statistics', qos.LATCHED),
           'sea_state_estimate': (PointCloud2, 'rollyaw/sea_state_estimate', qos.LATCHED),
           'calibration': (PointCloud2, 'rollyaw/calibration', qos.LATCHED),
           'guidance': (PointCloud2, 'rollyaw/guidance', qos.LATCHED),
           'parametric_roll': (Bool, 'rollyaw/parametric_roll', qos.LATCHED),
           'quiescence': (PointCloud2, 'rollyaw/quiescence', qos.OUTPUT),
           'diagnostics': (DiagnosticArray, '/diagnostics', qos.OUTPUT)}
# The sea-state inputs: one value each, handed to the core as they are (reliable, depth 10).
WAVE_INPUTS = {'frequency': Float64, 'amplitude': Float64, 'significant_height': Float64, 'peak_period': Float64,
               'spectrum': Float64MultiArray, 'wave_direction': Float64}
# The ship's own sensors (best effort: a subscription that matches any publisher).
SENSOR_INPUTS = {'imu': Imu, 'velocity': TwistStamped, 'odom': Odometry}
# The table topics' columns (the forecast's row count follows forecast_horizon / forecast_step, the guidance
# table's its grid, the quiescence table's the window starts on quiescence_horizon; the others have one row).
TABLES = {'rao': RAO_FIELDS, 'sea_statistics': SEA_STATISTICS_FIELDS, 'sea_state_estimate': ESTIMATE_FIELDS,
          'calibration': CALIBRATION_FIELDS, 'guidance': GUIDANCE_FIELDS, 'forecast': FORECAST_FIELDS,
          'quiescence': QUIESCENCE_FIELDS}
