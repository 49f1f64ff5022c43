"""The one ROS_DOMAIN_ID lock of the repository, shared by the test suite (conftest.py) and the benchmarks.

A domain is taken by an exclusive ``flock`` on a per-domain lock file in the temp directory, held as long as
the returned handle stays open, so concurrent test runs and benchmarks on this machine never share a domain.
"""
import fcntl
import os
import random
import tempfile

DOMAINS = range(1, 102)
# Fast DDS 2.x (Jazzy's rmw_fastrtps) reads its default profile file from FASTRTPS_DEFAULT_PROFILES_FILE.
DISCOVERY_PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_discovery.xml')


def claim_domain():
    """(domain id, open lock handle) of a ROS_DOMAIN_ID in 1..101 that no other process holds; keep the handle
    open for as long as the domain is in use.
    """
    ids = list(DOMAINS)
    random.Random(os.getpid()).shuffle(ids)
    for domain in ids:
        handle = open(os.path.join(tempfile.gettempdir(), f'rollyaw_ros_test_domain_{domain}.lock'), 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return domain, handle
    raise RuntimeError(f'no free ROS_DOMAIN_ID in {DOMAINS.start}..{DOMAINS.stop - 1}')


def isolate(environ=os.environ):
    """Claim a domain and set the discovery variables in ``environ`` (subprocesses inherit them): localhost
    only, that domain, no static peers, and (unless ``environ`` names one) the Fast DDS participant profile
    :data:`DISCOVERY_PROFILE`, whose participants re-announce themselves every 0.5 s (why: the file).
    Returns the lock handle (keep it).
    """
    domain, handle = claim_domain()
    environ['ROS_DOMAIN_ID'] = str(domain)
    environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    environ.pop('ROS_STATIC_PEERS', None)
    environ.pop('ROS_LOCALHOST_ONLY', None)
    environ.setdefault('FASTRTPS_DEFAULT_PROFILES_FILE', DISCOVERY_PROFILE)
    return handle
