"""Helpers shared by the tests: the paper's tables, and running the CLI in-process."""
import contextlib
import csv
import io
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / 'data'


def _rows(path):
    with open(path, newline='') as handle:
        return list(csv.DictReader(line for line in handle if not line.startswith('#')))


def read_paper_tables():
    """{'table1': {col: array}, 'table2': {col: array}, 'table3': {case: {col: array (NaN = Absent)}}}."""
    t1 = _rows(ROOT / 'config' / 'vessels' / 'baghfalaki2012_table1.csv')
    t2 = _rows(DATA / 'table2_natural_frequencies.csv')
    t3 = _rows(DATA / 'table3_normalized_coefficients.csv')
    out = {'table1': {k: np.array([float(r[k]) for r in t1]) for k in t1[0]},
           'table2': {k: np.array([float(r[k]) for r in t2]) for k in t2[0]}, 'table3': {}}
    for case in 'ABC':
        rows = [r for r in t3 if r['case'] == case]
        out['table3'][case] = {k: np.array([float(r[k]) if r[k] != '' else np.nan for r in rows])
                               for k in rows[0] if k != 'case'}
    return out


def run_cli(*argv):
    """Run ``rollyaw`` in-process: (exit status, stdout, stderr)."""
    from rollyaw_ros.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main([str(a) for a in argv])
        except SystemExit as exc:
            status = exc.code
    return status, out.getvalue(), err.getvalue()


def slow_roll_imu_events(count=1500, seed=8):
    """IMU events every 0.1 s with no sea state: a 0.05 rad roll at 0.7 rad/s and a 1 rad heading, 0.008 rad noise
    on both (the data-driven filter starts on them within a minute).
    """
    import math

    from rollyaw_ros.io.recording import Event
    rng = np.random.default_rng(seed)
    return [Event(0.1 * k, 'imu', (0.05 * math.sin(0.7 * 0.1 * k) + 0.008 * rng.standard_normal(),
                                   1.0 + 0.008 * rng.standard_normal(), math.nan), None) for k in range(count)]
