#!/usr/bin/env python3
"""The forecast blend per horizon (issues 23, 26): the node's core replayed with and without the blend on the same
realizations, with zero, AR(16) and the best linear predictor at every horizon (docs/kalman.md, *The forecast
blend*).

    OPENBLAS_NUM_THREADS=1 nice -n 10 .venv/bin/python scripts/blend_eval.py --out blend_eval.json

``--ship 150m-8.5s --peak-ratio 1.0 --hs 2 --level 'told sea'`` (the defaults: the default vessel, its own
file and the sea told), ``--level 'imu only'`` (the default file, nothing told), ``--rate``, ``--runs``.
"""
import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rollyaw_ros.analysis.blend_eval import BlendEvalConfig, evaluate, markdown  # noqa: E402
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    d = BlendEvalConfig()
    p.add_argument('--ship', default=d.ship, help="'<length>m-<period>s' (the default vessel Froude-scaled)")
    p.add_argument('--peak-ratio', type=float, default=d.peak_ratio, help='sea peak over roll frequency')
    p.add_argument('--hs', type=float, default=d.hs, help='significant wave height, m')
    p.add_argument('--level', choices=('told sea', 'imu only'), default=d.level)
    p.add_argument('--sea', choices=('jonswap', 'regular'), default=d.sea, help='regular: --hs is the wave height')
    p.add_argument('--rate', type=float, default=d.rate, help='IMU rate, Hz')
    p.add_argument('--runs', type=int, default=d.runs)
    p.add_argument('--seed', type=int, default=d.seed)
    p.add_argument('--out', help='JSON file for every row')
    a = p.parse_args()
    cfg = replace(d, ship=a.ship, peak_ratio=a.peak_ratio, hs=a.hs, sea=a.sea, level=a.level, rate=a.rate, runs=a.runs,
                  seed=a.seed)
    t0 = time.time()
    rows = evaluate(load_vessel(resolve_vessel_path(NODE_VESSEL_FILE)), cfg,
                    lambda what: print(f'blend_eval: {what} ({time.time() - t0:.0f} s)', file=sys.stderr, flush=True))
    print(markdown(rows))
    if a.out:
        Path(a.out).write_text(json.dumps(rows, indent=1))


if __name__ == '__main__':
    main()
