"""A YAML reader for files a user names, with every limit enforced while parsing.

``yaml.safe_load`` builds only plain data, but it lets a small file cost unbounded time and memory: aliases
repeat whole subtrees (a 1 KB "billion laughs" file expands to 10^9 strings as soon as anything walks it),
deep nesting exhausts Python's recursion limit, a long sexagesimal integer (``1:2:3:...``) takes quadratic
time to convert, and some numbers and dates raise ValueError instead of a YAML error. :func:`load_yaml`
composes the document with a counting composer on libyaml's event parser and refuses, at the event that
crosses it:

- nesting deeper than :data:`MAX_DEPTH` levels;
- more than :data:`MAX_NODES` nodes, counting what aliases repeat (an alias costs the nodes of the
  subtree it names) and one node per 80 characters of a scalar;
- more than :data:`MAX_ALIASES` aliases, an alias to an anchor that is not yet complete (a cycle), an
  undefined alias, a duplicate anchor, a duplicate key in one mapping;
- a number written with more than :data:`MAX_NUMBER_CHARS` characters, a tag that is not a plain YAML
  type, a date or number that does not convert.

So a hostile file within the size limit of :mod:`.files` costs at most :data:`MAX_NODES` node events.
Faults raise the caller's error type with the line and column and never the file's content (an anchor,
key or tag appears only as a short escaped excerpt).
"""
from __future__ import annotations

import yaml
from yaml.composer import Composer
from yaml.constructor import ConstructorError, SafeConstructor
from yaml.error import Mark, MarkedYAMLError
from yaml.events import AliasEvent, ScalarEvent
from yaml.nodes import ScalarNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import Resolver
from yaml.scanner import Scanner

try:
    from yaml.cyaml import CParser
except ImportError:                     # PyYAML without libyaml
    CParser = None


from ..core.errors import bounded
from .files import quote

MAX_DEPTH = 32             # nesting levels of collections (a vessel file uses 4, a hull file 5)
MAX_NODES = 250_000        # nodes of the document with aliases expanded (scalars: one per 80 characters)
MAX_ALIASES = 1_000        # alias uses (e.g. one offsets list repeated along a parallel midbody)
MAX_NUMBER_CHARS = 100     # characters of a scalar that resolves to an int or a float
SCALAR_CHARS_PER_NODE = 80
_MERGE = 'tag:yaml.org,2002:merge'


class YamlLimitError(MarkedYAMLError):
    """A document that breaks one of the limits above (a YAMLError, with the mark where it happened).

    Parameters
    ----------
    problem : str
        What broke the limit.
    mark : yaml.Mark
        Where in the document.
    """

    def __init__(self, problem: str, mark: Mark) -> None:
        super().__init__(problem=problem, problem_mark=mark)


class _CountingComposer(Composer):
    """The PyYAML composer with the limits of this module checked at every event."""

    def __init__(self):
        Composer.__init__(self)
        self._depth = 0
        self._nodes = 0                 # nodes so far, aliases expanded
        self._aliases = 0
        self._weight = {}               # anchor -> nodes of its subtree, aliases expanded
        self._open = set()              # anchors whose node is still being composed

    def _charge(self, nodes, mark):
        self._nodes += nodes
        if self._nodes > MAX_NODES:
            raise YamlLimitError(f'more than {MAX_NODES} YAML nodes (aliases count the nodes they repeat)', mark)

    def compose_node(self, parent, index):
        if self.check_event(AliasEvent):
            event = self.get_event()
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise YamlLimitError(f'more than {MAX_ALIASES} YAML aliases', event.start_mark)
            if event.anchor in self._open:
                raise YamlLimitError(f'alias {quote(event.anchor)} refers to a node that contains it '
                                     '(a recursive structure)', event.start_mark)
            if event.anchor not in self.anchors:
                raise YamlLimitError(f'undefined alias {quote(event.anchor)}', event.start_mark)
            self._charge(self._weight[event.anchor], event.start_mark)
            return self.anchors[event.anchor]
        event = self.peek_event()
        anchor = event.anchor
        if anchor is not None and anchor in self.anchors:
            raise YamlLimitError(f'duplicate anchor {quote(anchor)}', event.start_mark)
        if self._depth >= MAX_DEPTH:
            raise YamlLimitError(f'YAML nested deeper than {MAX_DEPTH} levels', event.start_mark)
        start = self._nodes
        self._charge(1 + len(event.value) // SCALAR_CHARS_PER_NODE if isinstance(event, ScalarEvent) else 1,
                     event.start_mark)
        self._depth += 1
        if anchor is not None:
            self._open.add(anchor)
        node = Composer.compose_node(self, parent, index)
        self._depth -= 1
        if anchor is not None:
            self._open.discard(anchor)
            self._weight[anchor] = self._nodes - start
        return node

    def compose_mapping_node(self, anchor):
        node = Composer.compose_mapping_node(self, anchor)
        seen = set()
        for key, _ in node.value:
            if isinstance(key, ScalarNode) and key.tag != _MERGE:
                if (key.tag, key.value) in seen:
                    raise YamlLimitError(f'duplicate key {quote(key.value)} in one mapping', key.start_mark)
                seen.add((key.tag, key.value))
        return node

    def compose_document(self):
        node = Composer.compose_document(self)
        self._weight, self._open = {}, set()
        return node


class _Constructor(SafeConstructor):
    """SafeConstructor whose numbers, dates and unknown tags fail as YAML errors, never as ValueError."""

    def _guarded(self, node, convert, what):
        if len(node.value) > MAX_NUMBER_CHARS:
            raise ConstructorError(None, None, f'a {what} written with more than {MAX_NUMBER_CHARS} characters',
                                   node.start_mark)
        try:
            return convert(self, node)
        except (ValueError, OverflowError, TypeError):
            raise ConstructorError(None, None, f'cannot convert {quote(node.value)} to a {what}',
                                   node.start_mark) from None

    def construct_yaml_int(self, node):
        return self._guarded(node, SafeConstructor.construct_yaml_int, 'whole number')

    def construct_yaml_float(self, node):
        return self._guarded(node, SafeConstructor.construct_yaml_float, 'number')

    def construct_yaml_timestamp(self, node):
        return self._guarded(node, SafeConstructor.construct_yaml_timestamp, 'date')

    def construct_undefined(self, node):
        raise ConstructorError(None, None, f'tag {quote(node.tag)} is not a plain YAML type', node.start_mark)


_Constructor.add_constructor('tag:yaml.org,2002:int', _Constructor.construct_yaml_int)
_Constructor.add_constructor('tag:yaml.org,2002:float', _Constructor.construct_yaml_float)
_Constructor.add_constructor('tag:yaml.org,2002:timestamp', _Constructor.construct_yaml_timestamp)
_Constructor.add_constructor(None, _Constructor.construct_undefined)


class PyLoader(_CountingComposer, Reader, Scanner, Parser, _Constructor, Resolver):
    """The pure-Python parser with this module's composer and constructor (used without libyaml).

    Parameters
    ----------
    text : str
        The document.
    """

    def __init__(self, text: str) -> None:
        Reader.__init__(self, text)
        Scanner.__init__(self)
        Parser.__init__(self)
        _CountingComposer.__init__(self)
        _Constructor.__init__(self)
        Resolver.__init__(self)


if CParser is not None:
    class CLoader(_CountingComposer, CParser, _Constructor, Resolver):
        """libyaml's event parser (C, about 5 times faster) with this module's composer and constructor.

        The composer comes first in the MRO so that CParser's own node composition, which cannot be limited, is
        never used.

        Parameters
        ----------
        text : str
            The document.
        """

        def __init__(self, text: str) -> None:
            CParser.__init__(self, text)
            _CountingComposer.__init__(self)
            _Constructor.__init__(self)
            Resolver.__init__(self)
else:                                   # PyYAML built without libyaml: the same limits, slower
    CLoader = None

LOADERS = tuple(c for c in (CLoader, PyLoader) if c is not None)


def _describe(exc):
    """A YAMLError as 'at line L, column C: problem', without the file's text."""
    if isinstance(exc, yaml.reader.ReaderError):
        ch = exc.character
        code = ch if isinstance(ch, int) else ch[0] if isinstance(ch, (bytes, bytearray)) and ch else \
            ord(ch[0]) if isinstance(ch, str) and ch else 0
        return f'at character {exc.position}: unacceptable character #x{code:04x} (not printable text)'
    parts = [p for p in (getattr(exc, 'context', None), getattr(exc, 'problem', None)) if p]
    problem = ', '.join(parts) or type(exc).__name__
    mark = getattr(exc, 'problem_mark', None) or getattr(exc, 'context_mark', None)
    where = f'at line {mark.line + 1}, column {mark.column + 1}' if mark is not None else 'in the document'
    return f'{where}: {bounded(str(problem), 160)}'


def load_yaml(text: str, source: str, error_type: type[Exception], loader: type = LOADERS[0]) -> object:
    """The data of the single YAML document ``text`` (None if empty), built within this module's limits.

    Parameters
    ----------
    text : str
        The document.
    source : str
        The file's name in messages.
    error_type : type
        The exception raised on a fault.
    loader : type
        One of :data:`LOADERS` (libyaml's when PyYAML has it).

    Returns
    -------
    object
        Plain data: mappings, lists, str, int, float, bool, dates, None.

    Raises
    ------
    Exception
        ``error_type('SOURCE: not valid YAML at line L, column C: ...')`` (``refused YAML`` for a broken limit),
        never with the file's content.
    """
    parser = None
    try:
        parser = loader(text)            # the pure-Python reader checks the characters here
        return parser.get_single_data()
    except YamlLimitError as exc:
        raise error_type(bounded(f'{source}: refused YAML {_describe(exc)}')) from None
    except yaml.YAMLError as exc:
        raise error_type(bounded(f'{source}: not valid YAML {_describe(exc)}')) from None
    finally:
        if parser is not None:
            parser.dispose()
