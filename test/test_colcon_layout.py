"""The package builds with colcon as an ordinary ament_python package and its executables resolve the
way ``ros2 run rollyaw_ros <executable>`` resolves them.
"""
import json
import os
import subprocess
import sys

import pytest
from colcon_support import PACKAGE, ros2run_resolve

EXECUTABLES = ('rollyaw', 'rollyaw_node', 'wave_source')


def test_install_tree_is_ament_python(colcon_install):
    install, _ = colcon_install
    prefix = install / PACKAGE
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE
    assert marker.is_file(), 'resource index marker missing: ros2 cannot find the package'
    assert (prefix / 'share' / PACKAGE / 'package.xml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'vessels' / 'baghfalaki2012_table1.csv').is_file()


@pytest.mark.parametrize('executable', EXECUTABLES)
def test_executables_resolve_like_ros2run(colcon_install, executable):
    install, env = colcon_install
    prefix, path = ros2run_resolve(executable, env)
    assert os.path.realpath(prefix) == os.path.realpath(install / PACKAGE)
    assert path == os.path.join(prefix, 'lib', PACKAGE, executable)
    assert os.access(path, os.X_OK)


def test_installed_cli_runs_from_install_tree(colcon_install):
    install, env = colcon_install
    _, path = ros2run_resolve('rollyaw', env)
    workspace = install.parent  # run from the workspace, as a user would after sourcing
    # The three processes are independent: started together, then each awaited and judged.
    started = [subprocess.Popen(argv, env=env, cwd=workspace, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
               for argv in ([path, 'natfreq', '--format', 'csv'], [path, 'coefficients', '--format', 'json'],
                            [sys.executable, '-c', 'import rollyaw_ros; print(rollyaw_ros.__file__)'])]
    try:
        (natfreq, natfreq_err), (coefficients, _), (probe, probe_err) = (proc.communicate(timeout=60)
                                                                         for proc in started)
    finally:
        for proc in started:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    assert started[0].returncode == 0, natfreq_err
    lines = natfreq.strip().splitlines()
    assert lines[0].startswith('omega_rad_per_s,wn_rad_per_s')
    assert len(lines) == 13  # header + the 12 table frequencies
    # The default vessel comes from the installed share/ directory and the code from the install tree.
    vessel_file = json.loads(coefficients)['meta']['vessel_file']
    assert vessel_file.startswith(str(install / PACKAGE / 'share' / PACKAGE / 'config')), vessel_file
    assert started[2].returncode == 0, probe_err
    assert probe.strip().startswith(str(install / PACKAGE)), probe


def test_symlink_install_builds_and_resolves(tmp_path):
    """`colcon build --symlink-install` (the developer route; setuptools >= 80 breaks it) works too."""
    from colcon_support import colcon_build, sourced_environment
    install = colcon_build(tmp_path, symlink_install=True)
    env = sourced_environment(install)
    _, path = ros2run_resolve('rollyaw', env)
    proc = subprocess.run([path, 'rao', '--omega', '0.74', '--format', 'csv'], env=env, cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0].startswith('omega_rad_per_s,')
