#!/usr/bin/env python3
"""The parametric-roll detector's false-alarm design (docs/parametric_roll.md, "False-alarm design").

Simulates calibration records of seas without parametric excitation (rollyaw_ros.truth.parametric_truth;
families beam, head, following at roll periods 12, 16 and 25 s, seed 1000: not the evaluation's periods or
seeds), runs the detector and the baselines on them at 1 and 10 Hz with 0.5 deg IMU noise, and prints the
thresholds for a mean time between false alarms of 100 h (the detector's CUSUM and score alarms each at 200 h,
so that the two together meet it; the largest over the rates), as they are set in
ParametricRollOptions.threshold, ParametricRollOptions.score_threshold and analysis/parametric_eval.BASELINES.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python scripts/parametric_calibrate.py [--runs 8] [--json out.json]
"""
import argparse
import json
import sys

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from rollyaw_ros.analysis.parametric_eval import BASELINES, calibrate
from rollyaw_ros.identification.parametric_roll import ParametricRollOptions


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--runs', type=int, default=8, help='one-hour records per family and roll period (default 8)')
    p.add_argument('--seed', type=int, default=1000)
    p.add_argument('--mtbfa', type=float, default=100.0, help='design mean time between false alarms, h')
    p.add_argument('--json', help='write the whole result here')
    args = p.parse_args()
    with Progress(TextColumn('{task.description}'), BarColumn(), TimeElapsedColumn(),
                  console=Console(file=sys.stderr)) as bar:
        task = bar.add_task('calibration', total=None)
        res = calibrate(runs=args.runs, seed=args.seed, mtbfa_h=args.mtbfa,
                        progress=lambda i, n, what: bar.update(task, completed=i, total=n, description=what))
    for rate, row in res['rates'].items():
        for name, d in row.items():
            print(f'{rate:g} Hz {name:16s} threshold {d["threshold"]:.4g}  (tail u {d["u"]:.4g}, scale '
                  f'{d["scale"]:.4g}, excursions {d["rate_per_h"]:.3g}/h, tail {d["n_tail"]}, extrapolated '
                  f'{d["extrapolated"]})')
    print(f'{res["hours"]:g} h per rate; design ({args.mtbfa:g} h): {res["design"]}')
    o = ParametricRollOptions()
    print(f'in the code: threshold {o.threshold}, score_threshold {o.score_threshold}, baselines {BASELINES}')
    if args.json:
        with open(args.json, 'w') as handle:
            json.dump(res, handle, indent=1, default=float)


if __name__ == '__main__':
    main()
