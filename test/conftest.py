"""Test-run isolation, in one place.

Every DDS participant a test starts (in process, or in a subprocess that inherits this environment) keeps
discovery on localhost and uses a ROS_DOMAIN_ID that no other concurrent test run on this machine holds:
the domain is taken by an exclusive lock file, held for the whole run, so parallel runs never hear each other.
Its participants re-announce themselves every 0.5 s, not 3 s (test/fastdds_discovery.xml): on localhost two
processes found each other only at such an announcement, which made each multi-process test wait up to 3 s.

One BLAS / OpenMP thread per test process: set here, before anything imports numpy, and inherited by every
subprocess a test starts (the node, the CLI, colcon). On this 2-core machine a BLAS pool per process, with
the node processes and the DDS threads beside it, oversubscribed the cores: one test took 38 s in the suite
and 0.2 s alone. An explicit value in the environment wins; threadpoolctl caps the pools of whatever was
loaded before this file (nothing is today: pytest's own plugins do not import numpy).
"""
import os
import sys

for _name in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_name, '1')

import pytest  # noqa: E402 - after the thread limits above
from ros_domain import isolate  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

_THREADS = threadpool_limits(limits=int(os.environ['OPENBLAS_NUM_THREADS']))

# Set before any test module imports rclpy; subprocesses inherit it. The lock is held for the whole run.
_LOCK = isolate(os.environ)
# rclpy's own packages (the venv prefix) must resolve through the ament index.
_prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
if sys.prefix not in _prefixes:
    os.environ['AMENT_PREFIX_PATH'] = os.pathsep.join(_prefixes + [sys.prefix])
os.environ.setdefault('MPLBACKEND', 'Agg')


def pytest_report_header(config):
    return (f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']}")


@pytest.fixture(scope='session')
def vessel():
    """The embedded default vessel (the paper's 150 m ship)."""
    from rollyaw_ros.io.vessel_file import default_vessel
    return default_vessel()


@pytest.fixture(scope='session')
def paper_tables():
    """The paper's Tables 1-3 as read from the package's copies and test/data."""
    from test_support import read_paper_tables
    return read_paper_tables()


@pytest.fixture(scope='module')
def ros_context():
    """A private rclpy context for one test module (no signal handlers; shut down at the end)."""
    import rclpy
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)


@pytest.fixture
def rig(ros_context, request):
    """A rollyaw_node and a connected probe on one executor (parametrize with ``indirect`` parameter overrides)."""
    from test_node_harness import Rig
    r = Rig(ros_context, **getattr(request, 'param', {}))
    yield r
    r.close()


@pytest.fixture(scope='session')
def colcon_install(tmp_path_factory):
    """(install dir, sourced environment) of a colcon build of this repository in a scratch workspace."""
    from colcon_support import colcon_build, sourced_environment
    install = colcon_build(tmp_path_factory.mktemp('colcon_ws'))
    return install, sourced_environment(install)
