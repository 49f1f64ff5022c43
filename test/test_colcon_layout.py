"""The package builds with colcon as an ordinary ament_python package and its executables resolve the
way ``ros2 run rollyaw_ros <executable>`` resolves them.
"""
import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from colcon_support import PACKAGE, ros2run_resolve

EXECUTABLES = ('rollyaw', 'rollyaw_node', 'wave_source')
ROOT = Path(__file__).resolve().parents[1]
LAUNCH_FILE = ROOT / 'launch' / 'rollyaw.launch.py'


def test_the_launch_file_names_what_the_package_installs():
    """launch/rollyaw.launch.py, read (``launch`` and ``launch_ros`` are on no registry here; the file was run for
    real with ``ros2 launch``, docs/node.md *Launch file*): it parses, starts the package's own executables,
    its default parameter files are the installed ones, and its arguments are the docs' table.
    """
    tree = ast.parse(LAUNCH_FILE.read_text(), filename=str(LAUNCH_FILE))
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)]
    constants = {t.id: n.value.value for n in tree.body if isinstance(n, ast.Assign)
                 and isinstance(n.value, ast.Constant) for t in n.targets}
    keywords = {}
    for call in calls:
        for kw in call.keywords:
            if isinstance(kw.value, ast.Constant):
                keywords.setdefault(kw.arg, set()).add(kw.value.value)
            elif isinstance(kw.value, ast.Name) and kw.value.id in constants:
                keywords.setdefault(kw.arg, set()).add(constants[kw.value.id])
    assert keywords['package'] == {PACKAGE}
    setup_py = ast.parse((ROOT / 'setup.py').read_text())
    entry_points = ast.literal_eval(next(n.value for n in setup_py.body if isinstance(n, ast.Assign)
                                         and any(getattr(t, 'id', '') == 'ENTRY_POINTS' for t in n.targets)))
    assert keywords['executable'] == {'rollyaw_node', 'wave_source'} <= set(entry_points)
    assert keywords['name'] == {'rollyaw_node', 'wave_source'}          # the nodes' own default names
    arguments = next(n.value for n in tree.body if isinstance(n, ast.Assign)
                     and any(getattr(t, 'id', '') == 'ARGUMENTS' for t in n.targets))
    names = [el.elts[0].value for el in arguments.elts]
    assert len(names) == len(set(names)) == 7
    files = [c.value for el in arguments.elts for c in ast.walk(el.elts[1])
             if isinstance(c, ast.Constant) and str(c.value).endswith('.yaml')]
    assert files == ['rollyaw.yaml', 'wave_source.yaml'] and all((ROOT / 'config' / f).is_file() for f in files)
    docs = (ROOT / 'docs' / 'node.md').read_text()
    table = docs[docs.index('### Launch file'):]
    table = table[:table.index('\n\n', table.index('| Argument |'))]
    assert [row.split('`')[1] for row in table.splitlines() if row.startswith('| `')] == names
    assert f'ros2 launch {PACKAGE} {LAUNCH_FILE.name}' in (ROOT / 'README.md').read_text()


def test_install_tree_is_ament_python(colcon_install):
    install, _ = colcon_install
    prefix = install / PACKAGE
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE
    assert marker.is_file(), 'resource index marker missing: ros2 cannot find the package'
    assert (prefix / 'share' / PACKAGE / 'package.xml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'vessels' / 'baghfalaki2012_table1.csv').is_file()
    assert (prefix / 'share' / PACKAGE / 'launch' / LAUNCH_FILE.name).is_file(), 'ros2 launch cannot find it'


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
