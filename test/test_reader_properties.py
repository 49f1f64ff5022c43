"""Property-based tests (hypothesis) of every file reader and CLI value parser.

The property, for any input: it loads, or it raises the project's own error type (never another exception)
with a bounded one-line message that quotes nothing from the input beyond a short excerpt: no run of
``limit`` consecutive characters of any text the input carried appears in the message (``limit`` is
FILE_EXCERPT for file content, MAX_EXCERPT for CLI arguments). Runs are bounded (max_examples, no deadline)
so the suite stays fast.
"""
import argparse
import copy
import json
import string
import warnings

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_support import ROOT

from rollyaw_ros.cli import kf_cmd as cli_kf
from rollyaw_ros.cli import strip_cmd as cli_strip
from rollyaw_ros.cli.common import number, parse_grid
from rollyaw_ros.cli.groups_cmd import _case, _ic, _threshold
from rollyaw_ros.core.errors import MAX_EXCERPT, MAX_MESSAGE, InputError, RollyawError
from rollyaw_ros.core.hull import Hull, HullError
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.core.vessel import Vessel, VesselError
from rollyaw_ros.io.files import FILE_EXCERPT
from rollyaw_ros.io.hull_file import load_hull
from rollyaw_ros.io.kfeval_json import KfEvalFileError, read_kfeval_json
from rollyaw_ros.io.safe_yaml import LOADERS, load_yaml
from rollyaw_ros.io.vessel_file import default_vessel, load_vessel, vessel_to_dict

FAST = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
FEWER = settings(FAST, max_examples=30)

# "Secret" text: what a file named by mistake might hold (passwd-like lines, tokens, paths).
SECRET_ALPHABET = string.ascii_letters + string.digits + ':/_-.$ '
secrets = st.text(SECRET_ALPHABET, min_size=1, max_size=60)


def windows(text, limit):
    return {text[i:i + limit] for i in range(len(text) - limit + 1)}


def assert_clean(message, texts, limit=FILE_EXCERPT, max_len=MAX_MESSAGE):
    """One line, bounded, and no run of ``limit`` + 3 characters of any input text in it: an excerpt quotes
    at most ``limit`` - 1 characters, and its '...' marker may happen to continue the input's own dots.
    """
    assert '\n' not in message and len(message) <= max_len, message
    limit += 3
    for text in texts:
        for line in str(text).splitlines():
            for w in windows(line, limit):
                assert w not in message, (w, message)


def strings_in(value):
    """Every string (keys included) inside a parsed document."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from strings_in(k)
            yield from strings_in(v)
    elif isinstance(value, list):
        for v in value:
            yield from strings_in(v)


scalars = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30),
                    st.floats(allow_nan=True, allow_infinity=True), secrets,
                    st.sampled_from(['1.5', ' 2e3 ', 'nan', 'inf', '-1', '0', '1e999', '', 'SI', 'tonne']))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(secrets, inner, max_size=3)),
                      max_leaves=8)


@pytest.fixture(scope='module')
def vessel_doc():
    return vessel_to_dict(default_vessel())


def _paths(doc, prefix=()):
    """Every key path of a nested mapping/list document."""
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, prefix + (i,))


def _mutate(doc, data):
    """Up to three random edits of ``doc``: replace a value, delete a key, add a key."""
    doc = copy.deepcopy(doc)
    for _ in range(data.draw(st.integers(1, 3))):
        paths = [p for p in _paths(doc) if p]
        path = data.draw(st.sampled_from(paths))
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        action = data.draw(st.sampled_from(['set', 'set', 'delete', 'add']))
        if action == 'set':
            parent[path[-1]] = data.draw(values)
        elif action == 'delete' and isinstance(parent, dict):
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[data.draw(secrets)] = data.draw(values)
    return doc


def _dump(doc):
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=False, width=80)


def _text_mutations(text, data):
    """Random damage to a document's text: cut a slice, insert secret text, repeat a line."""
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 40)))
        action = data.draw(st.sampled_from(['cut', 'insert', 'insert', 'repeat']))
        if action == 'cut':
            text = text[:i] + text[j:]
        elif action == 'insert':
            text = text[:i] + data.draw(st.sampled_from(['', '\n', ': ', '- ', '&a ', '*a ', '!t ', '[', '{'])) \
                + data.draw(secrets) + text[i:]
        else:
            text = text[:i] + text[i:j] + text[i:]
    return text


@FAST
@given(data=st.data())
def test_vessel_documents_load_or_refuse_cleanly(tmp_path, vessel_doc, data):
    doc = _mutate(vessel_doc, data)
    path = tmp_path / 'v.yaml'
    path.write_text(_dump(doc))
    try:
        assert isinstance(load_vessel(path), Vessel)
    except VesselError as exc:
        assert_clean(str(exc), strings_in(doc))


@FAST
@given(data=st.data())
def test_damaged_vessel_text_loads_or_refuses_cleanly(tmp_path, vessel_doc, data):
    text = _text_mutations(_dump(vessel_doc), data)
    path = tmp_path / 'v.yaml'
    path.write_text(text)
    try:
        load_vessel(path)
    except VesselError as exc:
        assert_clean(str(exc), [text])


csv_cells = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), secrets,
                      st.sampled_from(['', 'nan', '1e999', '"', '1,2', '0x10', '1_0']))


@FAST
@given(data=st.data())
def test_vessel_coefficient_csv_loads_or_refuses_cleanly(tmp_path, data):
    src = (ROOT / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').read_text()
    lines = (ROOT / 'config' / 'vessels' / 'baghfalaki2012_table1.csv').read_text().splitlines()
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(lines) - 1))
        cells = lines[i].split(',')
        j = data.draw(st.integers(0, len(cells) - 1))
        cells[j] = data.draw(csv_cells)
        if data.draw(st.booleans()):
            cells.append(data.draw(csv_cells))
        lines[i] = ','.join(cells)
    text = '\n'.join(lines) + '\n'
    (tmp_path / 'baghfalaki2012_table1.csv').write_text(text)
    (tmp_path / 'v.yaml').write_text(src)
    with warnings.catch_warnings():
        warnings.simplefilter('error')          # no overflow on the way (a 1e300 cell was a RuntimeWarning)
        try:
            vessel = load_vessel(tmp_path / 'v.yaml')
        except VesselError as exc:
            assert_clean(str(exc), [text])
            return
        rao = compute_rao(vessel.table_coefficients())
    assert np.all(np.isfinite(rao.Z4c)) and np.all(np.isfinite(rao.Z6c))     # a loaded vessel: finite RAOs


def test_a_coefficient_finite_in_its_units_but_beyond_a_float_in_si_is_refused(tmp_path):
    # Found by the property test above: 1.8e305 t m^2 is 1.8e308 kg m^2, an overflow in the unit conversion (a
    # RuntimeWarning, then inf) before the limits were checked.
    src = (ROOT / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').read_text()
    lines = (ROOT / 'config' / 'vessels' / 'baghfalaki2012_table1.csv').read_text().splitlines()
    k = [i for i, line in enumerate(lines) if line and not line.startswith('#')][1]     # the first data row
    cells = lines[k].split(',')
    cells[1] = '1.797693134862316e+305'
    lines[k] = ','.join(cells)
    (tmp_path / 'baghfalaki2012_table1.csv').write_text('\n'.join(lines) + '\n')
    (tmp_path / 'v.yaml').write_text(src)
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        with pytest.raises(VesselError, match='beyond a floating-point number in SI'):
            load_vessel(tmp_path / 'v.yaml')


BOX = {'format': 'rollyaw_hull/1', 'name': 'box', 'rho': 1025.0, 'g': 9.81,
       'mass_properties': {'kg': 4.0, 'r44': 3.0, 'r66': 10.0, 'i46': 0.0},
       'sections': [{'x': -20.0, 'offsets': [[5.0, -2.5], [5.0, 0.0]]},
                    {'x': 0.0, 'lewis': {'beam': 10.0, 'draught': 2.5, 'area_coefficient': 0.9}},
                    {'x': 20.0, 'offsets': [[0.0, -2.5], [5.0, -2.5], [5.0, 0.0]]},
                    {'x': 25.0, 'empty': True}]}


@FAST
@given(data=st.data())
def test_hull_yaml_documents_load_or_refuse_cleanly(tmp_path, data):
    doc = _mutate(BOX, data)
    text = _dump(doc) if data.draw(st.booleans()) else _text_mutations(_dump(doc), data)
    path = tmp_path / 'h.yaml'
    path.write_text(text)
    try:
        assert isinstance(load_hull(path), Hull)
    except HullError as exc:
        assert_clean(str(exc), [text, *strings_in(doc)])


@FAST
@given(data=st.data())
def test_hull_csv_documents_load_or_refuse_cleanly(tmp_path, data):
    header = data.draw(st.one_of(st.sampled_from(['x_m,y_m,z_m', 'x_m,beam_m,draught_m,area_coefficient',
                                                  'x_m,y_m', 'x_m,y,z_m']), secrets))
    width = len(header.split(','))
    good = st.sampled_from(['0', '1', '-1', '2.5', '-2.5', '10', '0.9'])
    rows = data.draw(st.lists(st.lists(st.one_of(good, good, good, csv_cells), min_size=max(1, width - 1),
                                       max_size=width + 1), max_size=8))
    text = header + '\n' + ''.join(','.join(r) + '\n' for r in rows)
    path = tmp_path / 'h.csv'
    path.write_text(text)
    try:
        assert isinstance(load_hull(path), Hull)
    except HullError as exc:
        assert_clean(str(exc), [text])


yaml_text = st.text(alphabet=string.ascii_letters[:6] + string.digits[:4] + ' \n\t:-[]{},&*!#?|>\'".%@\\_',
                    max_size=200)


@FAST
@given(text=yaml_text, which=st.sampled_from(range(len(LOADERS))))
def test_any_text_parses_or_is_an_input_error(text, which):
    try:
        load_yaml(text, 'f.yaml', InputError, LOADERS[which])
    except InputError as exc:
        assert_clean(str(exc), [text])


# ------------------------------------------------------------------------------------ CLI value parsers

grid_text = st.text(alphabet='0123456789.:,-+eEnaif x', max_size=60)
CLI_LIMIT = MAX_EXCERPT + 1        # excerpt() shows MAX_EXCERPT characters of the repr, quotes included


@FAST
@given(text=grid_text, allow_zero=st.booleans())
def test_grid_parser_gives_a_valid_grid_or_a_clean_error(text, allow_zero):
    try:
        values = parse_grid(text, '--omega', 'rad/s', allow_zero=allow_zero, max_count=100_000)
    except argparse.ArgumentTypeError as exc:
        assert_clean(str(exc), [text], CLI_LIMIT)
        return
    assert values.ndim == 1 and 0 < values.size <= 100_000 and np.all(np.isfinite(values))
    assert np.all(values >= 0) and (allow_zero or np.all(values > 0))


@FAST
@given(text=st.one_of(grid_text, st.text(max_size=80)), integer=st.booleans(), low=st.sampled_from([None, 0.0, 1.0]))
def test_number_parser_gives_a_bounded_finite_value_or_a_clean_error(text, integer, low):
    convert = number(low, 100.0, integer=integer)
    try:
        value = convert(text)
    except argparse.ArgumentTypeError as exc:
        assert_clean(str(exc), [text], CLI_LIMIT)
        return
    assert np.isfinite(value) and value <= 100.0 and (low is None or value >= low)
    assert not integer or isinstance(value, int)


@FAST
@given(text=st.text(max_size=120))
def test_option_parsers_refuse_cleanly(text):
    for parse in (_case, _threshold, _ic, cli_strip.x_ref_option, cli_kf._filters, cli_kf._horizons):
        try:
            parse(text)
        except argparse.ArgumentTypeError as exc:
            assert_clean(str(exc), [text], CLI_LIMIT)


json_values = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), secrets),
                           lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                   st.dictionaries(secrets, inner, max_size=4)), max_leaves=10)
forecast_row = st.fixed_dictionaries({'model': st.one_of(st.sampled_from(['C', 'B', 'rao']), secrets),
                                      'scenario': st.one_of(st.sampled_from(['regular-0.5', 'heel']), secrets),
                                      'omega_rad_per_s': st.sampled_from([0.5, 0.74]),
                                      'horizon_s': st.floats(0, 30), 'roll_rms_rad': st.one_of(st.none(), st.floats()),
                                      'yaw_rms_rad': st.floats(0, 1)})


@FEWER
@given(doc=st.one_of(json_values, st.fixed_dictionaries({'forecast': st.lists(forecast_row, max_size=5),
                                                         'meta': json_values}),
                     st.fixed_dictionaries({'forecast': st.lists(forecast_row, max_size=5), 'scenarios': json_values})))
def test_kf_eval_json_reader_accepts_or_refuses_cleanly(tmp_path, doc):
    path = tmp_path / 'kf.json'
    path.write_text(json.dumps(doc))
    try:
        got = read_kfeval_json(path)
    except KfEvalFileError as exc:
        assert_clean(str(exc), strings_in(doc))
        return
    assert got['forecast'] and all(isinstance(r['model'], str) for r in got['forecast'])


def test_the_property_helpers_catch_a_leak():
    """The checks above can fail: a message that quotes a long input line is caught."""
    line = 'root:x:0:0:root:/root:/bin/bash'
    with pytest.raises(AssertionError):
        assert_clean(f"f: unknown key(s) {line}", [line])
    assert_clean(f"f: unknown key(s) {line[:FILE_EXCERPT - 1]}...", [line])
    assert issubclass(VesselError, RollyawError) and issubclass(HullError, RollyawError)
