"""The ``rollyaw`` command line (also ``python -m rollyaw_ros``): offline work on the same core as the node.

Each sub-command lives in a module of this package that exposes ``register(commands, plots)``: ``commands``
is the top-level sub-parser set, ``plots`` the set under ``rollyaw plot``. A bad argument or a bad input file
prints one ``rollyaw: error: ...`` line and exits with status 2 (the project's own errors,
:class:`~rollyaw_ros.core.errors.RollyawError`, and OS errors about a named file); any other exception is a
bug and shows its traceback.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from ..core.errors import RollyawError, bounded
from ..io.files import path_text

# Modules that contribute sub-commands, in the order their commands appear in --help.
COMMAND_MODULES = ('hydro_cmd', 'spectrum_cmd', 'polar_cmd', 'groups_cmd', 'kf_cmd', 'replay_cmd', 'seastate_cmd',
                   'decay_cmd', 'parametric_cmd', 'strip_cmd', 'bem_cmd', 'vessel_cmd', 'imports_cmd')


def one_line(message: object, limit: int = 600) -> str:
    """``message`` as one printable line (control characters escaped) of at most ``limit`` characters.

    The messages are built that way at their source; this keeps the promise for argparse's own messages, which
    quote arguments whole.

    Parameters
    ----------
    message : object
        The message (its ``str``).
    limit : int
        Largest length, characters.

    Returns
    -------
    str
        The line.
    """
    text = ''.join(c if c.isprintable() else repr(c)[1:-1] for c in str(message))
    return bounded(text, limit)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``rollyaw ...: error: message`` and exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Exit with status 2 and ``rollyaw ...: error: message (see rollyaw ... --help)`` on one line.

        Parameters
        ----------
        message : str
            argparse's message.
        """
        self.exit(2, f'{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n')


def build_parser() -> Parser:
    """The ``rollyaw`` parser with the sub-commands of every module of :data:`COMMAND_MODULES`."""
    parser = Parser(
        prog='rollyaw', description='Coupled roll-yaw response of a ship in beam waves (Baghfalaki, Das & Das '
        '2012): RAO tables, natural frequencies, irregular-sea statistics, group models, time-domain solutions, '
        'Kalman evaluation, strip theory; underway, the IMO MSC.1/Circ.1228 polar. SI units unless a column name '
        'says otherwise.')
    commands = parser.add_subparsers(dest='command', metavar='COMMAND')
    commands.required = True
    plot = commands.add_parser('plot', help='draw a figure to a PNG/PDF/SVG file')
    plots = plot.add_subparsers(dest='plot_command', metavar='FIGURE')
    plots.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(f'{__name__}.{name}').register(commands, plots)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rollyaw``: the exit status (2 and one line for a bad argument, input file or value).

    Parameters
    ----------
    argv : sequence of str or None
        The arguments (None: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0, 2 for the project's own errors and OS errors about a named file, 130 on Ctrl-C.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args) or 0
    except BrokenPipeError:  # e.g. `rollyaw rao | head`: the reader left, which is not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except RollyawError as exc:         # the project's own errors: a bad argument, file or value
        parser.exit(2, f'rollyaw: error: {one_line(exc)}\n')
    except OSError as exc:
        if exc.filename is None:        # not about a file the user named: a bug, show its traceback
            raise
        parser.exit(2, f'rollyaw: error: {path_text(exc.filename)}: {one_line(exc.strerror or exc)}\n')
    except KeyboardInterrupt:
        return 130
