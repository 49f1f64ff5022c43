"""Run every benchmark and print one table: ``.venv/bin/python bench/run.py [--quick] [--only NAME]``.

Each ``bench/bench_*.py`` module has ``rows(quick)`` returning a list of :class:`Row`. A row compares a
measurement with a baseline measured in the same run (these machines are noisy: absolute times vary,
ratios within one run are what to quote). Benchmarks are never part of the test suite.
"""
from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent


@dataclass
class Row:
    name: str            # what was measured
    value: float         # the measurement
    baseline_name: str   # what it is compared with (measured in the same run)
    baseline: float      # the baseline's measurement, same unit
    unit: str            # unit of value and baseline
    note: str = ''       # target, conditions

    @property
    def ratio(self):
        return self.value / self.baseline if self.baseline else float('nan')


def best_of(fn, repeat=5, number=1):
    """Smallest wall time (s) of ``repeat`` runs of ``number`` calls of ``fn``, per call."""
    best = float('inf')
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def _modules(only):
    for path in sorted(HERE.glob('bench_*.py')):
        if only and only not in path.stem:
            continue
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        yield path.stem, module


def _fmt(x):
    return f'{x:.4g}' if isinstance(x, float) else str(x)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--quick', action='store_true', help='smaller sizes (a smoke run, not for quoting)')
    parser.add_argument('--only', default='', help='run only benchmark modules whose name contains this')
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE.parent))
    rows = []
    for stem, module in _modules(args.only):
        t0 = time.perf_counter()
        got = module.rows(args.quick)
        print(f'# {stem}: {len(got)} row(s) in {time.perf_counter() - t0:.1f} s', file=sys.stderr)
        rows.extend(got)
    header = ['benchmark', 'value', 'baseline', 'baseline value', 'unit', 'ratio', 'note']
    table = [[r.name, _fmt(r.value), r.baseline_name, _fmt(r.baseline), r.unit, f'{r.ratio:.3g}', r.note]
             for r in rows]
    widths = [max(len(h), *(len(t[i]) for t in table)) if table else len(h) for i, h in enumerate(header)]
    print(' | '.join(h.ljust(w) for h, w in zip(header, widths)))
    print('-+-'.join('-' * w for w in widths))
    for t in table:
        print(' | '.join(c.ljust(w) for c, w in zip(t, widths)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
