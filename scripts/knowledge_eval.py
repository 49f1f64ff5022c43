#!/usr/bin/env python3
"""What each piece of knowledge about the ship buys (issue 23 item 6): the node's 5 s and 10 s roll forecast
replayed on an independent truth of a ship it has no vessel file for, knowing nothing but the IMU, then a vessel
file from the main particulars, the ship's own vessel file, and the sea state on the topics, with zero,
persistence, AR(16) and the best linear predictor in the same run.

    nice -n 10 .venv/bin/python scripts/knowledge_eval.py --out knowledge_eval.json

prints the Markdown table of docs/any_ship.md; ``--rate``, ``--runs``, ``--duration`` make other runs, ``--ships``
other ships and seas (``--ships 120m-11s:1.2:3``), ``--levels`` fewer knowledge levels (``--levels 'imu only'``),
``--set NAME=VALUE`` a node parameter other than its default (``--set forecast_blend_window=0``: the filter's
forecast alone).
"""
import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rollyaw_ros.analysis.knowledge_eval import LEVELS, KnowledgeEvalConfig, evaluate, markdown  # noqa: E402
from rollyaw_ros.app import parameters as P  # noqa: E402
from rollyaw_ros.core.errors import InputError  # noqa: E402
from rollyaw_ros.io.safe_yaml import load_yaml  # noqa: E402
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--runs', type=int, default=3, help='realizations per ship')
    p.add_argument('--duration', type=float, default=900.0, help='record length, s')
    p.add_argument('--rate', type=float, default=1.0, help='IMU rate, Hz')
    p.add_argument('--seed', type=int, default=23)
    p.add_argument('--ships', help="ship:peak_ratio:hs_m,... e.g. 120m-11s:1.2:3 (any <length>m-<period>s, the "
                                   "default vessel Froude-scaled; default: the ladder's two)")
    p.add_argument('--levels', help="comma-separated knowledge levels (default all: " + ', '.join(LEVELS) + ')')
    p.add_argument('--set', action='append', default=[], metavar='NAME=VALUE',
                   help='a node parameter other than its default (repeatable; the value read as YAML, checked as the '
                        'node checks it)')
    p.add_argument('--out', help='JSON file for every row')
    a = p.parse_args()
    vessel = load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))
    cfg = replace(KnowledgeEvalConfig(), runs=a.runs, duration=a.duration, rate=a.rate, seed=a.seed)
    if a.ships:
        cfg = replace(cfg, ships=tuple((k, float(r), float(h)) for k, r, h in
                                       (item.split(':') for item in a.ships.split(','))))
    if a.levels:
        cfg = replace(cfg, levels=tuple(x.strip() for x in a.levels.split(',')))
        unknown = set(cfg.levels) - set(LEVELS)
        if unknown:
            p.error(f'unknown levels {sorted(unknown)}; they are {", ".join(LEVELS)}')
    overrides = {}
    for item in a.set:       # each value read as YAML, as `ros2 param set` reads it, then the node's own checks
        name, sep, value = item.partition('=')
        if not sep or name not in P.BY_NAME:
            p.error(f'--set NAME=VALUE with a node parameter name; got {item!r}')
        try:
            overrides[name] = load_yaml(value, f'--set {name}', InputError)
        except InputError as exc:
            p.error(str(exc))
    reasons, _ = P.check(dict(P.defaults(), **overrides), changed=overrides)
    if reasons:
        p.error('--set: ' + '; '.join(reasons))
    cfg = replace(cfg, overrides=tuple(overrides.items()))
    t0 = time.time()
    rows = evaluate(vessel, cfg, lambda what: print(f'knowledge_eval: {what} ({time.time() - t0:.0f} s)',
                                                    file=sys.stderr, flush=True))
    print(markdown(rows))
    if a.out:
        Path(a.out).write_text(json.dumps(rows, indent=1, default=str))


if __name__ == '__main__':
    main()
