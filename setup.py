"""ament_python build of rollyaw_ros (colcon build, or pip install -e . in a virtual environment)."""
import os
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'rollyaw_ros'
ENTRY_POINTS = {
    'rollyaw': 'rollyaw_ros.cli:main',
    'rollyaw_node': 'rollyaw_ros.ros.node:main',
    'wave_source': 'rollyaw_ros.ros.wave_source:main',
}
ROS_EXECUTABLES = ('rollyaw_node', 'wave_source')     # take SIGINT/SIGTERM from their first line (ros/main.py)


def direct_script(name, target):
    """The body of executable ``name``: import ``target`` (module:function) directly and run it.

    setuptools' own wrapper (the one ``setup.py install`` and ``develop``, hence colcon, write) first imports
    importlib.metadata and scans the distributions on the path for the entry point: 25-40 ms in which a SIGINT
    ended the process with Python's KeyboardInterrupt traceback (docs/node.md, "Start-up and shutdown"). Here a
    ROS executable's first statements take SIGINT and SIGTERM with a handler that only records them, before any
    package code is imported; rollyaw_ros/ros/main.py then takes over and acts on what was recorded. The CLI
    ends with status 130 and no traceback on a Ctrl-C at any point, its imports included.
    """
    module, _, func = target.partition(':')
    head = f'# {PACKAGE} executable {name!r} (written by its setup.py: the entry point imported directly)\n'
    if name in ROS_EXECUTABLES:
        return head + (
            'import _signal  # built in: nothing to read from disk before both signals are taken\n'
            'import sys\n\n'
            "early = {'pending': [], 'inherited': {}}\n"
            'for _sig in (_signal.SIGINT, _signal.SIGTERM):\n'
            "    early['inherited'][_sig] = _signal.signal(_sig, lambda signum, _: early['pending'].append(signum))\n"
            'from rollyaw_ros.ros.main import quiet_startup_signals  # noqa: E402\n\n'
            f'quiet_startup_signals({name!r}, early)\n'
            f'from {module} import {func}  # noqa: E402\n\n'
            f'sys.exit({func}())\n')
    return head + (
        'import sys\n\n'
        'try:\n'
        f'    from {module} import {func}\n'
        f'    code = {func}()\n'
        'except KeyboardInterrupt:\n'
        '    code = 130\n'
        'sys.exit(code)\n')


def use_direct_scripts():
    """Make setuptools write :func:`direct_script` wrappers for ``install`` and ``develop`` (colcon, with and
    without --symlink-install); left as setuptools has it where its script writer is not there to replace.
    """
    try:
        from setuptools.command import easy_install
    except ImportError:            # a setuptools without easy_install (>= 80: colcon --symlink-install breaks)
        return
    base = easy_install.ScriptWriter

    class DirectScriptWriter(base):
        @classmethod
        def get_args(cls, dist, header=None):
            header = cls.get_header() if header is None else header
            names = list(dist.get_entry_map('console_scripts'))
            if any(name not in ENTRY_POINTS for name in names) or dist.get_entry_map('gui_scripts'):
                yield from base.get_args(dist, header)          # not this package's entry points
                return
            for name in names:
                cls._ensure_safe_name(name)
                yield from cls._get_script_args('console', name, header, direct_script(name, ENTRY_POINTS[name]))

    if base.best() is base:        # POSIX (Windows has its own writer): replace it for this build only
        easy_install.ScriptWriter = DirectScriptWriter


use_direct_scripts()


def tree(src, dest_root):
    """data_files entries for every file under ``src``, keeping its sub-directories under ``dest_root``."""
    entries = {}
    for path in sorted(glob(os.path.join(src, '**', '*'), recursive=True)):
        if os.path.isfile(path):
            rel_dir = os.path.relpath(os.path.dirname(path), src)
            dest = os.path.normpath(os.path.join(dest_root, rel_dir))
            entries.setdefault(dest, []).append(path)
    return sorted(entries.items())


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'bench']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/launch', sorted(glob('launch/*.launch.py'))),
        *tree('config', os.path.join('share', PACKAGE, 'config')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='rollyaw_ros developers',
    maintainer_email='rollyaw@example.com',
    description='Coupled roll-yaw RAO, group model, Kalman propagation and resonance warnings for ROS 2.',
    license='Apache-2.0',
    entry_points={'console_scripts': [f'{name} = {target}' for name, target in ENTRY_POINTS.items()]},
)
