"""Progress of long offline work on stderr, the package's one progress mechanism (rich).

:func:`progress_bar` is a context manager that yields a :class:`Tracker` (``advance(n)``, ``describe(text)``).
Whether a bar is drawn (:func:`wants_bar`): ``enabled`` True draws it, even when stderr is not a terminal (asked
for: a command's ``--progress``); False never (``--no-progress``); None, the default, only when stderr is a
terminal, so that a pipe, a log file or a test's captured stderr gets neither a bar nor its control characters.
The bar goes to stderr, never into a command's table on stdout.
"""
from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Iterator


class Tracker:
    """What a running task tells its bar: ``advance(n=1)`` steps done, ``describe(text)`` what it is on now.

    Without a bar (not drawn) both do nothing.

    Parameters
    ----------
    bar : rich.progress.Progress, optional
        The bar (None: not drawn).
    task : rich.progress.TaskID, optional
        The bar's task.
    description : str
        The task's description, which :meth:`describe` extends.
    """

    def __init__(self, bar: object | None = None, task: object | None = None, description: str = '') -> None:
        self._bar, self._task, self._description = bar, task, description

    def advance(self, n: int = 1) -> None:
        """Count steps done.

        Parameters
        ----------
        n : int
            Steps.
        """
        if self._bar is not None:
            self._bar.advance(self._task, n)

    def describe(self, text: str) -> None:
        """Say what the task is on now, after its description.

        Parameters
        ----------
        text : str
            The current item.
        """
        if self._bar is not None:
            self._bar.update(self._task, description=f'{self._description} {text}'.rstrip())


def _console(force):
    from rich.console import Console
    return Console(file=sys.stderr, force_terminal=True if force else None)


def wants_bar(enabled: bool | None = None) -> bool:
    """Whether :func:`progress_bar` draws: ``enabled`` if True or False, else whether stderr is a terminal.

    Parameters
    ----------
    enabled : bool, optional
        True: draw, False: never, None: only on a terminal.

    Returns
    -------
    bool
        Whether a bar is drawn.
    """
    if enabled is not None:
        return bool(enabled)
    return _console(False).is_terminal


@contextlib.contextmanager
def progress_bar(description: str, total: int, enabled: bool | None = None, unit: str = '') -> Iterator[Tracker]:
    """A bar of ``total`` steps on stderr, drawn as :func:`wants_bar` says (a context manager).

    Parameters
    ----------
    description : str
        What the bar counts.
    total : int
        Steps.
    enabled : bool, optional
        As :func:`wants_bar` takes it.
    unit : str
        The name of a step, after the count.

    Yields
    ------
    Tracker
        The tracker of the bar (doing nothing when none is drawn).
    """
    if not wants_bar(enabled):
        yield Tracker()
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
    columns = (TextColumn('[progress.description]{task.description}'), BarColumn(), MofNCompleteColumn(),
               TextColumn(unit), TimeElapsedColumn())
    with Progress(*columns, console=_console(enabled), transient=False) as bar:
        task = bar.add_task(description, total=total)
        yield Tracker(bar, task, description)


def add_progress_options(parser: argparse.ArgumentParser) -> None:
    """``--progress`` / ``--no-progress`` on an argparse parser; read them with :func:`progress_choice`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or sub-parser) to extend.
    """
    group = parser.add_mutually_exclusive_group()
    group.add_argument('--progress', dest='progress', action='store_true',
                       help='draw the progress bar on stderr even when stderr is not a terminal')
    group.add_argument('--no-progress', dest='progress', action='store_false',
                       help='no progress bar on stderr (default: a bar only when stderr is a terminal)')
    parser.set_defaults(progress=None)


def progress_choice(args: argparse.Namespace) -> bool | None:
    """True, False or None (stderr decides) from the options :func:`add_progress_options` added.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    bool or None
        The ``enabled`` of :func:`progress_bar`.
    """
    return getattr(args, 'progress', None)
