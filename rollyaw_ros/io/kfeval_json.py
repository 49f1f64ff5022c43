"""Saved ``rollyaw kf-eval --format json`` documents (``rollyaw plot kf-eval --input``): read and check.

Two kinds: the Monte Carlo evaluation (``forecast`` rows of model, omega_rad_per_s, horizon_s, roll_rms_rad,
yaw_rms_rad) and the scenario evaluation (``scenarios`` plus ``forecast`` rows of scenario, model, horizon_s,
roll_rms_rad). The file is size-limited (:mod:`.files`), its JSON nesting bounded, and every row the plot
draws is checked; faults name the file, the row and the rule, never the content.
"""
from __future__ import annotations

import json
import math
import os

from ..core.errors import InputError, bounded
from .files import MAX_FILE_BYTES, kind_of, path_text, read_text_limited

MAX_FREQUENCIES = 50       # rows of panels in the Monte Carlo figure
MAX_SCENARIOS = 60         # panels in the scenario figure
MAX_MODELS = 20            # curves per panel
MAX_NAME_CHARS = 60        # characters of a model or scenario name
KIND = 'a `rollyaw kf-eval --format json` output'


class KfEvalFileError(InputError):
    """A kf-eval JSON document that cannot be plotted; the message names the file, row and rule."""


def _finite(value, none_ok=False):
    if value is None:
        return none_ok
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)


def _name(value):
    return isinstance(value, str) and 0 < len(value) <= MAX_NAME_CHARS and value.isprintable()


def read_kfeval_json(path: str | os.PathLike, max_bytes: int = MAX_FILE_BYTES) -> dict[str, object]:
    """A saved kf-eval document, with only what the plots use.

    Parameters
    ----------
    path : str or os.PathLike
        The JSON file.
    max_bytes : int
        Largest file read, bytes.

    Returns
    -------
    dict
        ``forecast`` rows (horizons in s, RMS errors in rad, frequencies in rad/s), ``scenarios`` for a
        scenario evaluation, and ``meta.vessel`` when it is short printable text.

    Raises
    ------
    KfEvalFileError
        For an unreadable or oversized file, JSON that is invalid or nested too deep, a document of another
        kind, a row the plot cannot draw, or more panels or models than a figure takes.
    """
    shown = path_text(path)
    text = read_text_limited(path, KfEvalFileError, 'kf-eval JSON file', max_bytes)
    try:
        doc = json.loads(text)
    except RecursionError:               # json's decoder recurses per nesting level
        raise KfEvalFileError(f'{shown}: not {KIND} (nested too deep)') from None
    except ValueError as exc:            # JSONDecodeError, or an integer of more than 4300 digits
        where = f' at line {exc.lineno}, column {exc.colno}' if isinstance(exc, json.JSONDecodeError) else ''
        raise KfEvalFileError(f'{shown}: not valid JSON{where}') from None
    rows = doc.get('forecast') if isinstance(doc, dict) else None
    if not isinstance(rows, list) or not rows:
        raise KfEvalFileError(f"{shown}: not {KIND} (expected a mapping with a non-empty 'forecast' list, got "
                              f'{kind_of(doc)})')
    scenarios = 'scenarios' in doc
    for i, row in enumerate(rows):
        if scenarios:
            ok = (isinstance(row, dict) and _name(row.get('scenario')) and _name(row.get('model'))
                  and _finite(row.get('horizon_s')) and _finite(row.get('roll_rms_rad')))
            rule = ("needs 'scenario' and 'model' (text, at most 60 characters), finite 'horizon_s' and "
                    "'roll_rms_rad'")
        else:
            ok = (isinstance(row, dict) and _name(row.get('model')) and _finite(row.get('omega_rad_per_s'))
                  and _finite(row.get('horizon_s')) and _finite(row.get('roll_rms_rad'), True)
                  and _finite(row.get('yaw_rms_rad'), True))
            rule = ("needs 'model' (text, at most 60 characters), finite 'omega_rad_per_s' and 'horizon_s', and "
                    "'roll_rms_rad', 'yaw_rms_rad' (numbers or null)")
        if not ok:
            raise KfEvalFileError(bounded(f'{shown}: forecast row {i}: {rule}'))
    panels = len({r['scenario'] if scenarios else r['omega_rad_per_s'] for r in rows})
    models = len({r['model'] for r in rows})
    most = MAX_SCENARIOS if scenarios else MAX_FREQUENCIES
    if panels > most or models > MAX_MODELS:
        what = 'scenarios' if scenarios else 'wave frequencies'
        raise KfEvalFileError(f'{shown}: {panels} {what}, {models} model(s): a figure takes at most {most} '
                              f'{what} and {MAX_MODELS} models')
    meta = doc.get('meta')
    vessel = meta.get('vessel') if isinstance(meta, dict) else None
    title = vessel if isinstance(vessel, str) and len(vessel) <= 200 and vessel.isprintable() else ''
    out = {'forecast': rows, 'meta': {'vessel': title}}
    if scenarios:
        out['scenarios'] = doc['scenarios'] if isinstance(doc['scenarios'], list) else []
    return out
