#!/usr/bin/env python3
"""Markdown tables (degrees) of `rollyaw kf-eval --scenarios ... --format json` outputs, for docs/kalman.md.

.venv/bin/python scripts/kf_scenarios_md.py spectral.json [group.json ...]
"""
import json
import math
import sys


def deg(x):
    return '' if x is None or (isinstance(x, float) and math.isnan(x)) else f'{math.degrees(x):.3g}'


def main(paths):
    rows = []
    for p in paths:
        with open(p) as f:
            rows += json.load(f)['scenarios']
    names = list(dict.fromkeys(r['scenario'] for r in rows))
    by = {(r['scenario'], r['model']): r for r in rows}
    baselines = ('zero', 'persistence', 'ar', 'blp', 'blp+heading')
    filters = [m for m in dict.fromkeys(r['model'] for r in rows) if m not in baselines]
    print('| scenario | roll RMS | ' + ' | '.join(f'{m} 5 s' for m in filters)
          + ' | zero 5 s | persistence 5 s | AR 5 s | ' + ' | '.join(f'{m}/zero' for m in filters) + ' |')
    print('|' + '---|' * (5 + 2 * len(filters)))
    for n in names:
        z, p, a = by[(n, 'zero')], by[(n, 'persistence')], by[(n, 'ar')]
        cells = [n, deg(z['roll_true_rms_rad'])]
        cells += [deg(by[(n, m)]['roll_fc5_rms_rad']) if (n, m) in by else '' for m in filters]
        cells += [deg(z['roll_fc5_rms_rad']), deg(p['roll_fc5_rms_rad']), deg(a['roll_fc5_rms_rad'])]
        cells += [f"{by[(n, m)]['roll_fc5_rms_rad'] / z['roll_fc5_rms_rad']:.2f}" if (n, m) in by else ''
                  for m in filters]
        print('| ' + ' | '.join(cells) + ' |')
    if any(r['model'] == 'blp' for r in rows):
        print()
        print('| scenario | ' + ' | '.join(f'{m} 5 s | {m} 10 s' for m in filters)
              + ' | AR 5 s | AR 10 s | BLP 5 s | BLP 10 s | '
              + ' | '.join(f'{m}/BLP 5 s | {m}/BLP 10 s' for m in filters) + ' |')
        print('|' + '---|' * (5 + 4 * len(filters)))
        for n in names:
            a, b = by[(n, 'ar')], by.get((n, 'blp'))
            if b is None:
                continue
            cells = [n]
            for m in filters:
                r = by.get((n, m), {})
                cells += [deg(r.get('roll_fc5_rms_rad')), deg(r.get('roll_fc10_rms_rad'))]
            cells += [deg(a['roll_fc5_rms_rad']), deg(a.get('roll_fc10_rms_rad')), deg(b['roll_fc5_rms_rad']),
                      deg(b.get('roll_fc10_rms_rad'))]
            for m in filters:
                r = by.get((n, m), {})
                cells += [f"{r['roll_fc5_over_blp']:.3f}" if 'roll_fc5_over_blp' in r else '',
                          f"{r['roll_fc10_over_blp']:.3f}" if 'roll_fc10_over_blp' in r else '']
            print('| ' + ' | '.join(cells) + ' |')
    print()
    print('| scenario | filter | roll est RMS | yaw est RMS | yaw 5 s (persistence) | roll est ±2σ | roll 5 s ±2σ '
          '| yaw est ±2σ | gated | inflations | lock-out resets | resets |')
    print('|' + '---|' * 12)
    for n in names:
        for m in filters:
            r = by.get((n, m))
            if r is None:
                continue
            print(f"| {n} | {m} | {deg(r['roll_est_rms_rad'])} | {deg(r['yaw_est_rms_rad'])} | "
                  f"{deg(r['yaw_fc5_rms_rad'])} ({deg(by[(n, 'persistence')]['yaw_fc5_rms_rad'])}) | "
                  f"{100 * r['roll_est_cover']:.1f} % | {100 * r['roll_fc5_cover']:.1f} % | "
                  f"{100 * r['yaw_est_cover']:.1f} % | {100 * r['gated_fraction']:.2f} % | {r['inflations']} | "
                  f"{r['lockouts']} | {r['resets']} |")


if __name__ == '__main__':
    main(sys.argv[1:])
