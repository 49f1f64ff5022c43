"""The safe YAML reader (rollyaw_ros.io.safe_yaml): every limit holds while parsing, on both parsers.

Each hostile document here reproduced a failure of ``yaml.safe_load`` as the readers used it before: the
1 KB "billion laughs" file (a 5 MB refusal reason), 20,000-deep nesting (RecursionError), ValueError from
numbers and dates, a quadratic sexagesimal integer. Now each is one InputError with a short message.
"""
import sys

import pytest
import yaml

from rollyaw_ros.core.errors import MAX_MESSAGE, InputError
from rollyaw_ros.io import safe_yaml
from rollyaw_ros.io.safe_yaml import LOADERS, MAX_ALIASES, MAX_DEPTH, MAX_NODES, load_yaml


def laughs(levels=9, width=9):
    """The classic: each level a list of ``width`` aliases of the one below; width^levels strings."""
    lines = ['a0: &a0 [' + ', '.join(['lol'] * width) + ']']
    for i in range(1, levels):
        lines.append(f'a{i}: &a{i} [' + ', '.join([f'*a{i - 1}'] * width) + ']')
    return '\n'.join(lines) + '\n'


def refuse(text, loader, match=None):
    with pytest.raises(InputError, match=match) as info:
        load_yaml(text, 'f.yaml', InputError, loader)
    message = str(info.value)
    assert message.startswith('f.yaml: ') and len(message) <= MAX_MESSAGE and '\n' not in message
    return message


@pytest.fixture(params=LOADERS, ids=lambda c: c.__name__)
def loader(request):
    return request.param


def test_plain_documents_load_as_safe_load_does(loader):
    for text in ('a: 1', '[1, 2.5, {x: y}]', 'x: .nan\ny: -.inf\nz: 0x1f\nw: 1_000\nv: null\nu: true',
                 'k: !!binary aGk=', '\ufeffa: 1', '', '# only a comment\n', 'a: |\n  two\n  lines\n',
                 'base: &b {m: 1, n: 2}\nx: {<<: *b, m: 3}', 'p: &p [1, 2]\nq: [*p, *p]'):
        got, want = load_yaml(text, 'f', InputError, loader), yaml.safe_load(text)
        assert repr(got) == repr(want), text


def test_billion_laughs_is_refused_at_once_with_a_short_message(loader):
    assert len(laughs()) < 1024                                   # the issue's 1 KB file
    message = refuse(laughs(), loader, f'more than {MAX_NODES} YAML nodes')
    assert 'lol' not in message
    # a few aliases of a small anchor are fine (e.g. one offsets list along a parallel midbody)
    assert len(load_yaml(laughs(levels=3, width=5), 'f', InputError, loader)['a2']) == 5


@pytest.mark.parametrize('shape', ['flow_seq', 'flow_map', 'block_seq', 'block_map'])
def test_deep_nesting_is_refused_without_recursion_error(loader, shape):
    n = 20_000
    text = {'flow_seq': '[' * n + ']' * n, 'flow_map': '{a: ' * n + '1' + '}' * n,
            'block_seq': '- ' * n + '1', 'block_map': ''.join(' ' * i + 'a:\n' for i in range(n // 10))}[shape]
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(400)          # the composer's recursion is bounded by MAX_DEPTH, not the stack
    try:
        refuse(text, loader, 'nested deeper than|nesting depth')
    finally:
        sys.setrecursionlimit(limit)
    load_yaml('[' * MAX_DEPTH + ']' * MAX_DEPTH, 'f', InputError, loader)   # the limit itself is fine


def test_node_and_alias_budgets(loader, monkeypatch):
    monkeypatch.setattr(safe_yaml, 'MAX_NODES', 2000)        # the counting, at a size quick to parse
    load_yaml('[' + '1, ' * 1990 + ']', 'f', InputError, loader)
    refuse('[' + '1, ' * 2010 + ']', loader, 'more than 2000 YAML nodes')
    # an alias costs the nodes it repeats: 10 x 300 repeated nodes break the budget, 5 x 300 do not
    anchor = 'p: &p [' + '1, ' * 299 + ']\n'
    load_yaml(anchor + 'q: [' + '*p, ' * 5 + ']', 'f', InputError, loader)
    refuse(anchor + 'q: [' + '*p, ' * 10 + ']', loader, 'more than 2000 YAML nodes')
    # a long scalar counts one node per 80 characters, so repeating it is charged for its length
    refuse(f'a: &a {"x" * 80 * 500}\nb: [*a, *a, *a, *a]', loader, 'YAML nodes')
    monkeypatch.undo()
    refuse('a: &a 1\nb: [' + '*a, ' * (MAX_ALIASES + 1) + ']', loader, f'more than {MAX_ALIASES} YAML aliases')


@pytest.mark.parametrize('text,match', [
    ('a: &a [*a]', 'refers to a node that contains it'),
    ('a: &a {b: *a}', 'refers to a node that contains it'),
    ('a: *nowhere', "undefined alias 'nowhere'"),
    ('a: &x 1\nb: &x 2', "duplicate anchor 'x'"),
    ('mass: 1\nmass: 2', "duplicate key 'mass'"),
    ('x: 0b_', 'cannot convert'),
    ('x: 0x_', 'cannot convert'),
    ('x: 2024-13-45', 'cannot convert'),
    ('x: ' + '1' * 5000, 'more than 100 characters'),
    ('x: ' + '1:' * 60 + '1', 'more than 100 characters'),          # sexagesimal: quadratic to convert
    ('x: !!python/object/apply:os.system [ls]', 'not a plain YAML type'),
    ('x: !custom 1', "tag '!custom' is not a plain YAML type"),
    ('a: 1\n---\nb: 2', 'single document'),
    ('a: [1\n', 'not valid YAML at line 2'),
    ('\x00', 'unacceptable character #x0000'),
    ('? [1]\n: 2', 'unhashable key'),
])
def test_bad_documents_are_input_errors(loader, text, match):
    refuse(text, loader, match)


def test_anchor_key_and_tag_text_is_only_an_excerpt(loader):
    secret = 'root_x_0_0_root_root_bin_bash_' * 4
    for text in (f'a: *{secret}', f'a: &{secret} 1\nb: &{secret} 2', f'{secret}: 1\n{secret}: 2',
                 f'x: !{secret} 1'):
        message = refuse(text, loader)
        assert secret[:30] not in message, message


def test_merge_keys_may_override_without_a_duplicate_error(loader):
    doc = load_yaml('b: &b {m: 1}\nx:\n  <<: *b\n  m: 2\n', 'f', InputError, loader)
    assert doc['x'] == {'m': 2}


# ------------------------------------------------------------------------------------------ ROS 2 parameter files
RCL_CASES = ('1e6', '1.0e6', '1E6', '-.5e-3', '20', '20.0', '010', '-010', '08', '00', '0x1f', '0X1F', '-0x10',
             '0x7fffffffffffffff', '0x8000000000000000', '9223372036854775808', '-9223372036854775808',
             '99999999999999999999', '1e400', '1e-400', '1e-310', '0.0', '0e0', '1.', '.5', '+5', '-0', 'inf', 'INF',
             '-Infinity', 'nan', '+nan', '.inf', '+.Inf', '-.INF', '.nan', '-.nan', '.iNf', '0x1p3', '0x1P3', '0x.8',
             'y', 'N', 'on', 'Off', 'oN', 'yes', 'NO', 'True', 'tRue', '~', 'null', 'abc', '1_000', '1e', '12e',
             '0x', '1e5.5', '1:30', '0o17', '0b101', '1,5', "'1e6'", '"20"', '!!str 5')


def test_a_ros_parameters_file_is_typed_as_rcl_types_it(tmp_path):
    """`rollyaw replay` reads the node's parameters file: with YAML 1.1's rules ``forecast_horizon: 1e3`` was the
    string '1e3' (refused: "must be a number") where the node, through rcl, gets 1000.0; ``010`` was 10, rcl's 8.
    The truth here is rcl itself: the same file given to a real rclpy context with ``--params-file``.
    """
    import rclpy
    from rclpy.parameter import Parameter

    from rollyaw_ros.io.safe_yaml import ROS_LOADERS
    path = tmp_path / 'params.yaml'
    path.write_text('t:\n  ros__parameters:\n' + ''.join(f'    p{i}: {c}\n' for i, c in enumerate(RCL_CASES)))
    ctx = rclpy.Context()
    rclpy.init(args=['--ros-args', '--params-file', str(path)], context=ctx)
    try:
        node = rclpy.create_node('t', context=ctx, automatically_declare_parameters_from_overrides=True,
                                 start_parameter_services=False)
        rcl = [node.get_parameter(f'p{i}') for i in range(len(RCL_CASES))]
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
    assert all(p.type_ != Parameter.Type.NOT_SET for p in rcl)
    for loader in ROS_LOADERS:
        ours = load_yaml(path.read_text(), 'params.yaml', InputError, loader)['t']['ros__parameters']
        for i, (case, theirs) in enumerate(zip(RCL_CASES, rcl)):
            mine, want = ours[f'p{i}'], theirs.value
            assert type(mine) is type(want) and (mine == want or (mine != mine and want != want)), (case, mine, want)
    # keys stay names; a value-less key stays None (rcl refuses the file; the parameter checks refuse None)
    assert load_yaml('010: y\non:\n', 'f', InputError, ROS_LOADERS[0]) == {'010': True, 'on': None}


def test_replay_reads_a_parameters_file_as_the_node_does(tmp_path):
    from rollyaw_ros.app.parameters import load_params
    path = tmp_path / 'p.yaml'
    path.write_text('rollyaw_node:\n  ros__parameters:\n    forecast_horizon: 3e1\n    update_rate: 1e1\n')
    values, _ = load_params(str(path))
    assert values['forecast_horizon'] == 30.0 and values['update_rate'] == 10.0
    path.write_text('rollyaw_node:\n  ros__parameters:\n    forecast_horizon: "3e1"\n')
    with pytest.raises(InputError, match='forecast_horizon must be a number'):
        load_params(str(path))
