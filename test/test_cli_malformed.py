"""Malformed command lines, table-driven (issue 15, items 3 and 6): every call exits 2 with exactly one
``rollyaw ...: error: ...`` line on stderr, nothing on stdout, no traceback, and a bounded message.

The table holds the issue's findings (``rao --omega 0.3:1.2:1e-7`` ran past 60 s, ``kf-eval --duration
1e9`` died with MemoryError, deep YAML to ``rao --vessel`` and ``strip`` gave RecursionError, ``strip`` of a
header-only CSV an IndexError) and the rest of its 68-call list: bad numbers, NaN/inf, huge grids and
simulations, missing/unreadable/huge/binary/deep/alias files, empty CSVs, wrong columns, bad JSON. All run
in-process (test_support.run_cli); the budget refusals happen before any work starts.
"""
import os

import pytest
import yaml
from test_support import ROOT, run_cli

from rollyaw_ros.io.vessel_file import default_vessel, vessel_to_dict

HULLS = ROOT / 'config' / 'hulls'
BOX = HULLS / 'box_150m_bt2.yaml'
STRIP = ('--omega', '0.5,0.6', '--i46', '0', '--out', '{tmp}/out.yaml')


def _laughs():
    lines = ['a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]']
    lines += [f'a{i}: &a{i} [' + ', '.join([f'*a{i - 1}'] * 9) + ']' for i in range(1, 9)]
    return '\n'.join(lines) + '\n'


@pytest.fixture(scope='module')
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('malformed')
    texts = {
        'deep.yaml': '[' * 20_000 + ']' * 20_000,
        'deep_block.yaml': '- ' * 20_000 + '1\n',
        'deep_map.yaml': '{a: ' * 20_000 + '1' + '}' * 20_000,
        'laughs.yaml': _laughs(),
        'empty.yaml': '',
        'list.yaml': '- 1\n- 2\n',
        'badyaml.yaml': 'format: rollyaw_vessel/1\nunits: [SI\n',
        'tag.yaml': 'format: !!python/object/apply:os.system [ls]\n',
        'date.yaml': 'format: rollyaw_vessel/1\nunits: 2024-13-45\n',
        'dupkey.yaml': 'format: rollyaw_vessel/1\nformat: rollyaw_vessel/1\n',
        'foreign.yaml': 'user: alice\npassword: hunter2\n',
        'wrongformat.yaml': 'format: rollyaw_hull/1\n',
        'partial.yaml': 'format: rollyaw_vessel/1\nunits: SI\n',
        'csvref.yaml': (ROOT / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').read_text()
        .replace('baghfalaki2012_table1.csv', 'bad_table.csv'),
        'bad_table.csv': 'omega,A44,A46\n0.3,1,2\n',
        'header.csv': 'x_m,y_m,z_m\n',
        'empty.csv': '',
        'comments.csv': '# nothing but a comment\n\n',
        'wrongcols.csv': 'x,y,z\n0,1,2\n',
        'badcols.csv': 'x_m,y_m\n0,1\n1,1\n',
        'ragged.csv': 'x_m,y_m,z_m\n0,0,-1\n0,1\n',
        'textcell.csv': 'x_m,y_m,z_m\n0,0,-1\n0,abc,0\n',
        'nancell.csv': 'x_m,y_m,z_m\n0,0,-1\n0,1,0\nnan,0,-1\nnan,1,0\n',
        'infcell.csv': 'x_m,beam_m,draught_m,area_coefficient\n0,10,4,0.9\ninf,10,4,0.9\n',
        'onestation.csv': 'x_m,y_m,z_m\n0,0,-1\n0,1,0\n',
        'valid.csv': 'x_m,y_m,z_m\n-20,5,-2.5\n-20,5,0\n0,5,-2.5\n0,5,0\n20,5,-2.5\n20,5,0\n',
        'hugefield.csv': 'x_m,y_m,z_m\n"' + 'a' * 200_000 + '"\n',
        'nul.csv': 'x_m,y_m,z_m\n0,\x00,1\n',
        'hull_deep.yaml': 'format: rollyaw_hull/1\nsections: ' + '[' * 5000 + ']' * 5000 + '\n',
        'hull_unknown.yaml': 'format: rollyaw_hull/1\ncolour: red\n',
        'kf_bad.json': '{"forecast": [',
        'kf_deep.json': '[' * 100_000 + ']' * 100_000,
        'kf_wrong.json': '{"forecast": [{"model": "C"}]}',
        'kf_list.json': '[1, 2, 3]',
        'kf_many.json': '{"forecast": [' + ','.join(
            f'{{"model": "C", "omega_rad_per_s": {0.3 + 0.01 * i}, "horizon_s": 0, "roll_rms_rad": 0.1, '
            f'"yaw_rms_rad": 0.1}}' for i in range(60)) + ']}',
        'kf_bignum.json': '{"forecast": [{"model": "C", "omega_rad_per_s": ' + '9' * 5000 + '}]}',
        'spec_header.csv': 'omega_rad_per_s,S_m2_s_per_rad\n',
        'spec_field.csv': 'omega_rad_per_s,S_m2_s_per_rad\n"' + 'a' * 200_000 + '",1\n',
        'replay_span.csv': 't_s,roll_rad,yaw_rad,omega_rad_per_s,amplitude_m\n0,0,0,0.5,0.5\n1e9,0,0,,\n',
        'replay_cols.csv': 'time,roll\n0,0\n',
        'replay_text.csv': 't_s,roll_rad,yaw_rad\n0,abc,0\n',
        'seastate_ok.csv': 't_s,roll_rad,yaw_rad\n0,0,0\n1,0.01,0\n',
        'seastate_noimu.csv': 't_s,roll_rad,yaw_rad,hs_m\n0,,,2\n',
        'params_unknown.yaml': 'rollyaw_node:\n  ros__parameters:\n    root_x_0_0_root_root_bin_bash_secret_line: 1\n',
        'viscous_list.yaml': (ROOT / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml').read_text()
        .replace('baghfalaki2012_table1.csv', str(ROOT / 'config' / 'vessels' / 'baghfalaki2012_table1.csv'))
        + 'viscous_roll_damping:\n  ikeda_hull: [a, b]\n',
    }
    for name, text in texts.items():
        (tmp / name).write_text(text)
    stiff = vessel_to_dict(default_vessel())          # loads (within every bound), but its wn is ~7e5 rad/s
    stiff['particulars'].update(mass=1e16, gm=1e4)
    (tmp / 'stiff.yaml').write_text(yaml.safe_dump(stiff))
    (tmp / 'binary.yaml').write_bytes(bytes(range(256)) * 16)
    (tmp / 'latin1.yaml').write_bytes('format: rollyaw_vessel/1\nname: Sm\xf8rebr\xf8d\n'.encode('latin-1'))
    (tmp / 'png.csv').write_bytes(b'\x89PNG\r\n\x1a\n' + bytes(200))
    with open(tmp / 'huge.yaml', 'wb') as handle:             # sparse: 5 MiB without writing them
        handle.truncate(5 * 1024 * 1024)
    with open(tmp / 'huge.csv', 'wb') as handle:
        handle.truncate(5 * 1024 * 1024)
    (tmp / 'adir.yaml').mkdir()
    os.mkfifo(tmp / 'fifo.yaml')
    (tmp / 'loop.yaml').symlink_to(tmp / 'loop.yaml')
    (tmp / 'dangling.yaml').symlink_to(tmp / 'nowhere.yaml')
    (tmp / 'noperm.yaml').write_text('units: [')             # unreadable unless root; invalid if read
    os.chmod(tmp / 'noperm.yaml', 0)
    return tmp


def S(*argv):
    return argv


CASES = {
    # --- the issue's findings
    'rao: 9e6 frequencies (ran past 60 s)': S('rao', '--omega', '0.3:1.2:1e-7'),
    'kf-eval: 1e9 s (MemoryError)': S('kf-eval', '--duration', '1e9'),
    'rao: deep YAML (RecursionError)': S('rao', '--vessel', '{tmp}/deep.yaml'),
    'strip: deep YAML (RecursionError)': S('strip', '{tmp}/deep.yaml', *STRIP),
    'strip: header-only CSV (IndexError)': S('strip', '{tmp}/header.csv', *STRIP),
    'rao: billion laughs (52 MB line)': S('rao', '--vessel', '{tmp}/laughs.yaml'),
    # --- bad numbers, NaN/inf, ranges
    'rao: omega below the table': S('rao', '--omega', '0.1'),
    'rao: omega text': S('rao', '--omega', 'abc'),
    'rao: omega empty': S('rao', '--omega', ''),
    'rao: omega comma only': S('rao', '--omega', ',,,'),
    'rao: omega nan': S('rao', '--omega', 'nan'),
    'rao: omega inf': S('rao', '--omega', 'inf'),
    'rao: omega -inf in a list': S('rao', '--omega', '0.5,-inf'),
    'rao: omega negative': S('rao', '--omega', '-1'),
    'rao: omega zero': S('rao', '--omega', '0'),
    'rao: grid reversed': S('rao', '--omega', '1:0.5:0.1'),
    'rao: grid step zero': S('rao', '--omega', '0.3:1.2:0'),
    'rao: grid four parts': S('rao', '--omega', '0.3:1.2:0.1:5'),
    'rao: grid nan step': S('rao', '--omega', '0.3:1.2:nan'),
    'rao: grid of 1e300 values': S('rao', '--omega', '0.3:1.2:1e-300'),
    'rao: omega 100k characters': S('rao', '--omega', 'x' * 100_000),
    'rao: newline in omega': S('rao', '--omega', '0.5\n0.6'),
    'natfreq: 2e6 frequencies': S('natfreq', '--omega', '0.3:1.2:4.5e-7'),
    'coefficients: 5e6 frequencies': S('coefficients', '--omega', '0.3:1.2:1.8e-7'),
    'coefficients: bad format': S('coefficients', '--format', 'xml'),
    'groups: 1e6 frequencies': S('groups', '--case', 'C', '--omega', '0.3:1.2:9e-7'),
    'groups: bad case': S('groups', '--case', 'Q'),
    'groups: case 100k characters': S('groups', '--case', 'A' * 100_000),
    'groups: negative threshold': S('groups', '--threshold', '-1'),
    'groups: nan threshold': S('groups', '--threshold', 'nan'),
    'groups: case and threshold': S('groups', '--case', 'A', '--threshold', '0.1'),
    'plot rao: 9e6 frequencies': S('plot', 'rao', '--omega', '0.3:1.2:1e-7', '--out', '{tmp}/r.png'),
    'plot rao: no such directory': S('plot', 'rao', '--out', '{tmp}/no/such/dir/r.png'),
    'simulate: 1e12 samples': S('simulate', '--omega', '0.5', '--t-end', '1e9', '--dt', '1e-3'),
    'simulate: t_end/dt overflows': S('simulate', '--omega', '0.5', '--t-end', '1e308', '--dt', '1e-308'),
    'simulate: dt zero': S('simulate', '--omega', '0.5', '--dt', '0'),
    'simulate: t_end negative': S('simulate', '--omega', '0.5', '--t-end', '-1'),
    'simulate: omega nan': S('simulate', '--omega', 'nan'),
    'simulate: omega outside': S('simulate', '--omega', '5'),
    'simulate: bad initial condition': S('simulate', '--omega', '0.5', '--ic', '1,2,3'),
    'simulate: nan initial condition': S('simulate', '--omega', '0.5', '--ic', 'nan,0,0,0'),
    'simulate: phase inf': S('simulate', '--omega', '0.5', '--phase-deg', 'inf'),
    'simulate: closed form, no family': S('simulate', '--omega', '0.5', '--method', 'closed'),
    'plot simulate: 1e8 samples x curves': S('plot', 'simulate', '--omega', '0.5,0.6', '--t-end', '1e6',
                                             '--dt', '0.01', '--out', '{tmp}/s.png'),
    'kf-eval: 1e6 runs': S('kf-eval', '--runs', '1000000'),
    'kf-eval: runs zero': S('kf-eval', '--runs', '0'),
    'kf-eval: runs not whole': S('kf-eval', '--runs', '1.5'),
    'kf-eval: runs 5000 digits': S('kf-eval', '--runs', '9' * 5000),
    'kf-eval: imu rate 1e9': S('kf-eval', '--imu-rate', '1e9'),
    'kf-eval: duration x rate overflows': S('kf-eval', '--duration', '1e308', '--imu-rate', '1e4'),
    'kf-eval: burn-in past duration': S('kf-eval', '--duration', '10', '--burn-in', '20'),
    'kf-eval: horizon off the IMU grid': S('kf-eval', '--duration', '100', '--horizon', '0.05'),
    'kf-eval: horizon grid too long': S('kf-eval', '--horizon', '0:1e6:0.1'),
    'kf-eval: bad filters': S('kf-eval', '--filters', 'C,Z'),
    'kf-eval: gate probability zero': S('kf-eval', '--gate-probability', '0'),
    'kf-eval: gate probability 1e-320 (every update gated: TypeError)': S('kf-eval', '--gate-probability', '1e-320'),
    'kf-eval: omega outside': S('kf-eval', '--omega', '2.0'),
    'kf-eval: a stiff vessel (hung in sub-steps)': S('kf-eval', '--vessel', '{tmp}/stiff.yaml', '--omega', '0.5',
                                                     '--runs', '1', '--duration', '100'),
    'strip: 1e5 frequencies x 400 panels': S('strip', BOX, '--omega', '0.3:1.2:1e-5', '--panels', '400',
                                             '--i46', '0', '--out', '{tmp}/o.yaml'),
    'strip: panels 3': S('strip', BOX, *STRIP, '--panels', '3'),
    'strip: panels 1e9': S('strip', BOX, *STRIP, '--panels', '1000000000'),
    'strip: one frequency': S('strip', BOX, '--omega', '0.5', '--i46', '0', '--out', '{tmp}/o.yaml'),
    'strip: decreasing omega': S('strip', BOX, '--omega', '0.6,0.5', '--i46', '0', '--out', '{tmp}/o.yaml'),
    'strip: unstable KG': S('strip', BOX, *STRIP, '--kg', '50'),
    'strip: x-ref nan': S('strip', BOX, *STRIP, '--x-ref', 'nan'),
    'strip: rho inf': S('strip', BOX, *STRIP, '--rho', 'inf'),
    'strip: viscous fraction 1': S('strip', BOX, *STRIP, '--b44-visc-fraction', '1'),
    'strip: missing i46': S('strip', '{tmp}/valid.csv', '--omega', '0.5,0.6', '--kg', '2', '--r44', '4',
                            '--r66', '12', '--out', '{tmp}/o.yaml'),
    'strip: missing kg': S('strip', '{tmp}/valid.csv', *STRIP, '--r44', '4', '--r66', '12'),
    'strip: output directory missing': S('strip', BOX, '--omega', '0.5,0.6', '--i46', '0',
                                         '--out', '{tmp}/no/such/o.yaml'),
    # --- files
    'rao: vessel missing': S('rao', '--vessel', '{tmp}/absent.yaml'),
    'rao: vessel is a directory': S('rao', '--vessel', '{tmp}/adir.yaml'),
    'rao: vessel is a FIFO': S('rao', '--vessel', '{tmp}/fifo.yaml'),
    'rao: vessel is /dev/zero': S('rao', '--vessel', '/dev/zero'),
    'rao: vessel symlink loop': S('rao', '--vessel', '{tmp}/loop.yaml'),
    'rao: vessel dangling symlink': S('rao', '--vessel', '{tmp}/dangling.yaml'),
    'rao: vessel unreadable': S('rao', '--vessel', '{tmp}/noperm.yaml'),
    'rao: vessel name too long': S('rao', '--vessel', '{tmp}/' + 'n' * 5000 + '.yaml'),
    'rao: vessel huge': S('rao', '--vessel', '{tmp}/huge.yaml'),
    'rao: vessel binary': S('rao', '--vessel', '{tmp}/binary.yaml'),
    'rao: vessel latin-1': S('rao', '--vessel', '{tmp}/latin1.yaml'),
    'rao: vessel deep block': S('rao', '--vessel', '{tmp}/deep_block.yaml'),
    'rao: vessel deep mapping': S('rao', '--vessel', '{tmp}/deep_map.yaml'),
    'rao: vessel empty': S('rao', '--vessel', '{tmp}/empty.yaml'),
    'rao: vessel a list': S('rao', '--vessel', '{tmp}/list.yaml'),
    'rao: vessel bad YAML': S('rao', '--vessel', '{tmp}/badyaml.yaml'),
    'rao: vessel python tag': S('rao', '--vessel', '{tmp}/tag.yaml'),
    'rao: vessel bad date': S('rao', '--vessel', '{tmp}/date.yaml'),
    'rao: vessel duplicate key': S('rao', '--vessel', '{tmp}/dupkey.yaml'),
    'rao: vessel foreign mapping': S('rao', '--vessel', '{tmp}/foreign.yaml'),
    'rao: vessel wrong format': S('rao', '--vessel', '{tmp}/wrongformat.yaml'),
    'rao: vessel missing fields': S('rao', '--vessel', '{tmp}/partial.yaml'),
    'rao: vessel table wrong columns': S('rao', '--vessel', '{tmp}/csvref.yaml'),
    'rao: vessel is a hull CSV': S('rao', '--vessel', '{tmp}/header.csv'),
    'strip: hull missing': S('strip', '{tmp}/absent.csv', *STRIP),
    'strip: hull directory': S('strip', '{tmp}/adir.yaml', *STRIP),
    'strip: hull huge CSV': S('strip', '{tmp}/huge.csv', *STRIP),
    'strip: hull binary CSV': S('strip', '{tmp}/png.csv', *STRIP),
    'strip: hull empty CSV': S('strip', '{tmp}/empty.csv', *STRIP),
    'strip: hull comments-only CSV': S('strip', '{tmp}/comments.csv', *STRIP),
    'strip: hull wrong columns': S('strip', '{tmp}/wrongcols.csv', *STRIP),
    'strip: hull two columns': S('strip', '{tmp}/badcols.csv', *STRIP),
    'strip: hull ragged row': S('strip', '{tmp}/ragged.csv', *STRIP),
    'strip: hull text cell': S('strip', '{tmp}/textcell.csv', *STRIP),
    'strip: hull nan station': S('strip', '{tmp}/nancell.csv', *STRIP),
    'strip: hull inf station': S('strip', '{tmp}/infcell.csv', *STRIP),
    'strip: hull one station': S('strip', '{tmp}/onestation.csv', *STRIP),
    'strip: hull 200k-character field': S('strip', '{tmp}/hugefield.csv', *STRIP),
    'strip: hull NUL in CSV': S('strip', '{tmp}/nul.csv', *STRIP),
    'strip: hull deep YAML': S('strip', '{tmp}/hull_deep.yaml', *STRIP),
    'strip: hull billion laughs': S('strip', '{tmp}/laughs.yaml', *STRIP),
    'strip: hull unknown key': S('strip', '{tmp}/hull_unknown.yaml', *STRIP),
    'strip: hull is a vessel file': S('strip', ROOT / 'config' / 'vessels' / 'baghfalaki2012_150m.yaml', *STRIP),
    'plot kf-eval: input missing': S('plot', 'kf-eval', '--input', '{tmp}/absent.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: input not JSON': S('plot', 'kf-eval', '--input', '{tmp}/kf_bad.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: input deep JSON': S('plot', 'kf-eval', '--input', '{tmp}/kf_deep.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: input wrong rows': S('plot', 'kf-eval', '--input', '{tmp}/kf_wrong.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: input a list': S('plot', 'kf-eval', '--input', '{tmp}/kf_list.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: 60 frequencies': S('plot', 'kf-eval', '--input', '{tmp}/kf_many.json', '--out', '{tmp}/k.png'),
    'plot kf-eval: 5000-digit number': S('plot', 'kf-eval', '--input', '{tmp}/kf_bignum.json', '--out',
                                         '{tmp}/k.png'),
    'plot kf-eval: input binary': S('plot', 'kf-eval', '--input', '{tmp}/binary.yaml', '--out', '{tmp}/k.png'),
    'plot kf-eval: 60 frequencies to run': S('plot', 'kf-eval', '--omega', '0.3:0.9:0.01', '--out', '{tmp}/k.png'),
    # --- commands added with the seas, BEM and filter work
    'spectrum: 1e8 sea states': S('spectrum', '--hs', '0.5:10:1e-3', '--tp', '4:20:1e-3'),
    'spectrum: header-only file': S('spectrum', '--spectrum', '{tmp}/spec_header.csv'),
    'spectrum: 200k-character field': S('spectrum', '--spectrum', '{tmp}/spec_field.csv'),
    'spectrum: spectrum is a FIFO': S('spectrum', '--spectrum', '{tmp}/fifo.yaml'),
    'plot spectrum: 1e8 sea states': S('plot', 'spectrum', '--hs', '0.5:10:1e-3', '--tp', '4:20:1e-3', '--out',
                                       '{tmp}/sp.png'),
    'rao: amplitude-linearized 1e6 frequencies': S('rao', '--vessel', 'baghfalaki2012_150m_viscous.yaml',
                                                   '--wave-amplitude', '1', '--omega', '0.3:1.2:9e-7'),
    'kf-eval: 1e6 scenario runs': S('kf-eval', '--scenarios', 'all', '--runs', '1000000'),
    'kf-eval: unknown scenario': S('kf-eval', '--scenarios', 'nowhere' * 1000),
    'kf-eval: scenario burn-in past the last origin': S('kf-eval', '--scenarios', 'regular-0.5', '--duration', '100',
                                                        '--burn-in', '75'),
    # options a mode would ignore (stop 35's audit): refused, not silently dropped
    'kf-eval --scenarios: --imu-rate': S('kf-eval', '--scenarios', 'regular-0.5', '--imu-rate', '1'),
    'kf-eval --scenarios: --horizon': S('kf-eval', '--scenarios', 'regular-0.5', '--horizon', '0:10:1'),
    'kf-eval --scenarios: a PSD': S('kf-eval', '--scenarios', 'regular-0.5', '--wave-psd', '0.5'),
    'kf-eval --ships: --burn-in': S('kf-eval', '--ships', '--burn-in', '300'),
    'kf-eval --ships: --roll-sigma-deg': S('kf-eval', '--ships', '--roll-sigma-deg', '1'),
    'kf-eval: --ships and --scenarios': S('kf-eval', '--ships', '--scenarios', 'all'),
    'kf-eval: --scenario-filters alone': S('kf-eval', '--scenario-filters', 'group'),
    'plot kf-eval: --ships': S('plot', 'kf-eval', '--ships', '--out', '{tmp}/k.png'),
    'plot kf-eval --scenarios: --omega': S('plot', 'kf-eval', '--scenarios', 'regular-0.5', '--omega', '0.6',
                                           '--out', '{tmp}/k.png'),
    'spectrum: --normalization with a file': S('spectrum', '--spectrum', '{tmp}/spec_header.csv', '--normalization',
                                               'dnv'),
    'plot seastate: --unknown-ship': S('plot', 'seastate', '--input', '{tmp}/seastate_ok.csv', '--unknown-ship',
                                       '--out', '{tmp}/s.png'),
    'replay: a 1e9 s span (2e10 ticks)': S('replay', '{tmp}/replay_span.csv'),
    'replay: missing columns': S('replay', '{tmp}/replay_cols.csv'),
    'replay: text in a number column': S('replay', '{tmp}/replay_text.csv'),
    'replay: 200k-character field': S('replay', '{tmp}/hugefield.csv'),
    'replay: input missing': S('replay', '{tmp}/absent.csv'),
    'replay: input binary': S('replay', '{tmp}/png.csv'),
    'replay: params deep YAML': S('replay', '{tmp}/replay_cols.csv', '--params', '{tmp}/deep_block.yaml'),
    'replay: params billion laughs': S('replay', '{tmp}/replay_cols.csv', '--params', '{tmp}/laughs.yaml'),
    'replay: params unknown key': S('replay', '{tmp}/replay_cols.csv', '--params', '{tmp}/params_unknown.yaml'),
    'replay: bad horizons': S('replay', '{tmp}/replay_cols.csv', '--horizons', '1,x' * 1000),
    'seastate: a 1e9 s span (1.7e7 estimates)': S('seastate', '--input', '{tmp}/replay_span.csv'),
    'seastate: missing columns': S('seastate', '--input', '{tmp}/replay_cols.csv'),
    'seastate: text in a number column': S('seastate', '--input', '{tmp}/replay_text.csv'),
    'seastate: 200k-character field': S('seastate', '--input', '{tmp}/hugefield.csv'),
    'seastate: input missing': S('seastate', '--input', '{tmp}/absent.csv'),
    'seastate: input binary': S('seastate', '--input', '{tmp}/png.csv'),
    'seastate: no IMU samples': S('seastate', '--input', '{tmp}/seastate_noimu.csv'),
    'seastate: window nan': S('seastate', '--input', '{tmp}/seastate_ok.csv', '--window', 'nan'),
    'seastate: step 0': S('seastate', '--input', '{tmp}/seastate_ok.csv', '--step', '0'),
    'seastate: min-window above window': S('seastate', '--input', '{tmp}/seastate_ok.csv', '--window', '100',
                                           '--min-window', '200'),
    'seastate: gamma 9': S('seastate', '--input', '{tmp}/seastate_ok.csv', '--gamma', '9'),
    'seastate: vessel deep YAML': S('seastate', '--input', '{tmp}/seastate_ok.csv', '--vessel', '{tmp}/deep.yaml'),
    'plot seastate: window too short to plot': S('plot', 'seastate', '--input', '{tmp}/seastate_ok.csv', '--out',
                                                 '{tmp}/s.png'),
    'plot seastate: input missing': S('plot', 'seastate', '--input', '{tmp}/absent.csv', '--out', '{tmp}/s.png'),
    'bem: 1 mm panels': S('bem', BOX, '--omega', '0.5,0.6', '--i46', '0', '--panel-size', '0.001',
                          '--out', '{tmp}/o.yaml'),
    'bem: --no-symmetry with a mesh': S('bem', '--mesh', '{tmp}/adir.yaml', '--omega', '0.5,0.6', '--no-symmetry'),
    'bem: mesh is a directory': S('bem', '--mesh', '{tmp}/adir.yaml', '--omega', '0.5,0.6', '--kg', '7',
                                  '--r44', '6', '--r66', '40', '--i46', '0', '--out', '{tmp}/o.yaml'),
    'import capytaine: not NetCDF': S('import', 'capytaine', '{tmp}/badyaml.yaml', '--out', '{tmp}/o.yaml'),
    'import capytaine: a FIFO': S('import', 'capytaine', '{tmp}/fifo.yaml', '--out', '{tmp}/o.yaml'),
    'import wamit: missing files': S('import', 'wamit', '{tmp}/nowhere', '--out', '{tmp}/o.yaml'),
    'strip: automatic panels x 1e5 frequencies': S('strip', BOX, '--omega', '0.3:1.2:1e-5', '--i46', '0',
                                                   '--out', '{tmp}/o.yaml'),
    'rao: viscous block with a list for ikeda_hull': S('rao', '--vessel', '{tmp}/viscous_list.yaml'),
    # --- the command line itself
    'no command': S(),
    'unknown command': S('fly'),
    'unknown option': S('rao', '--colour', 'red'),
    'stray argument with a newline': S('rao', 'a\nb'),
    'missing value': S('rao', '--omega'),
}


def _argv(argv, tmp):
    return [str(a).replace('{tmp}', str(tmp)) for a in argv]


@pytest.mark.parametrize('argv', list(CASES.values()), ids=list(CASES))
def test_a_malformed_call_exits_2_with_one_line(files, argv):
    status, out, err = run_cli(*_argv(argv, files))
    assert status == 2, (status, err[-500:])
    assert out == '', out[:300]
    assert err.count('\n') == 1 and err.endswith('\n'), err[-500:]
    assert err.startswith('rollyaw') and ': error: ' in err and 'Traceback' not in err, err
    assert len(err) <= 700, err[:300]


def test_the_table_covers_the_issue_list():
    assert len(CASES) >= 68


def test_a_budget_refusal_gives_the_estimate_and_the_way_out(files):
    _, _, err = run_cli('rao', '--omega', '0.3:1.2:1e-7')
    assert 'rao: 9000001 frequencies would take about' in err and '(estimate), over the memory budget' in err
    assert 'coarser --omega' in err and 'ROLLYAW_MEMORY_BUDGET_MIB' in err
    _, _, err = run_cli('kf-eval', '--duration', '1e9')
    assert '10000000000 steps' in err and 'over the time and memory budget' in err


def test_budgets_come_from_the_environment(monkeypatch):
    monkeypatch.setenv('ROLLYAW_TIME_BUDGET_S', '1e-9')
    status, _, err = run_cli('rao', '--omega', '0.5')                  # any work is over a 1 ns budget
    assert status == 2 and 'over the time budget of 1e-09 s' in err
    monkeypatch.setenv('ROLLYAW_TIME_BUDGET_S', 'soon')
    status, _, err = run_cli('rao', '--omega', '0.5')
    assert status == 2 and "ROLLYAW_TIME_BUDGET_S='soon': expected a finite number > 0" in err
    monkeypatch.delenv('ROLLYAW_TIME_BUDGET_S')
    monkeypatch.setenv('ROLLYAW_MEMORY_BUDGET_MIB', '1e9')             # a raised memory budget lets it run
    status, out, _ = run_cli('rao', '--omega', '0.3:1.2:0.01', '--format', 'csv')
    assert status == 0 and out.count('\n') == 92
