#!/usr/bin/env python3
"""Is the quiet-window probability calibrated (issue 25 item 3)? The node's core replayed on an independent
truth (rk4_truth: quadratic roll damping, JONSWAP beam seas) of the default vessel: at origins every 10 s, the
predicted P(|roll| < limit for the next 10 s) against what the true roll did, with persistence of quiet and
climatology on the same origins; the reliability table, Brier scores, hit and false-quiet rates at p >= 0.9.

    nice -n 10 .venv/bin/python scripts/quiescence_eval.py --out quiescence.json --plot quiescence.png

prints the Markdown tables of docs/parametric_roll.md (*Quiet windows*); ``--runs``, ``--duration``, ``--rate``
make other runs.
"""
import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rollyaw_ros.analysis.quiescence_eval import (  # noqa: E402
    QuiescenceEvalConfig,
    evaluate,
    markdown,
    reliability_plot,
)
from rollyaw_ros.io.progress import add_progress_options, progress_bar, progress_choice  # noqa: E402
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--runs', type=int, default=3, help='realizations per sea')
    p.add_argument('--duration', type=float, default=600.0, help='record length, s')
    p.add_argument('--rate', type=float, default=10.0, help='IMU rate, Hz')
    p.add_argument('--seed', type=int, default=25)
    p.add_argument('--no-sea', action='store_true', help='no sea state on the topics (the data-driven model)')
    p.add_argument('--rate-limit-factor', type=float, default=0.0,
                   help='> 0: also |roll rate| < this x the roll limit x 2 pi / Tp (quiescence_roll_rate_limit)')
    p.add_argument('--ship', default='', help="the truth's ship, '<length>m-<period>s' (the node's vessel "
                   'Froude-scaled; the node keeps its own vessel file; the seas scaled with the length)')
    p.add_argument('--out', help='JSON file of the result (every case probability and outcome)')
    p.add_argument('--plot', help='PNG file of the reliability diagram')
    add_progress_options(p)
    a = p.parse_args()
    vessel = load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))
    cfg = replace(QuiescenceEvalConfig(), runs=a.runs, duration=a.duration, rate=a.rate, seed=a.seed,
                  told=not a.no_sea, ship=a.ship, rate_limit_factor=a.rate_limit_factor)
    with progress_bar('quiescence-eval', len(cfg.seas) * cfg.runs, progress_choice(a), 'records') as bar:
        def step(what):
            bar.describe(what)
            bar.advance()
        result = evaluate(vessel, cfg, step)
    print(markdown(result, cfg.decision))
    if a.out:
        Path(a.out).write_text(json.dumps(result, indent=1, default=float))
    if a.plot:
        reliability_plot(result, a.plot)


if __name__ == '__main__':
    main()
