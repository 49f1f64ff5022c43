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

import math
import re
import sys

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

# ------------------------------------------------------------------------------------------ ROS 2 parameter files
# rcl's parameter-file parser (rcl_yaml_param_parser, parse.c get_value) types a plain (unquoted, untagged) scalar
# by its own rules, not YAML 1.1's: these words are booleans, a whole strtoll(value, base 0) an integer (0x1f
# hexadecimal, 010 octal), a whole strtod(value) without a range error a double (1e6, 1.0e6, inf, 0x1p3), .nan
# and [+-].inf the YAML forms; anything else a string (~ and null too). A quoted scalar is always a string.
ROS_TRUE = frozenset('Y y yes Yes YES true True TRUE on On ON'.split())
ROS_FALSE = frozenset('N n no No NO false False FALSE off Off OFF'.split())
_ROS_INT = re.compile(r'[-+]?(?:0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)')
_ROS_FLOAT = re.compile(r'[-+]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?'
                        r'|inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?)', re.IGNORECASE)
_ROS_HEX_FLOAT = re.compile(r'[-+]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][-+]?[0-9]+)?')
_ROS_SPECIAL = {'.nan': math.nan, '.NaN': math.nan, '.NAN': math.nan, **{f'{sign}.{inf}': -math.inf if sign == '-'
                else math.inf for sign in ('', '+', '-') for inf in ('inf', 'Inf', 'INF')}}
_ROS_SCALAR = 'tag:rollyaw,2026:ros-scalar'
_INT64 = 2 ** 63


def ros_scalar(text: str) -> bool | int | float | str:
    """The value rcl gives the plain YAML scalar ``text`` of a parameters file (rules above).

    Parameters
    ----------
    text : str
        The scalar as written (plain: not quoted, no tag).

    Returns
    -------
    bool, int, float or str
        As the node would get it.
    """
    if text in ROS_TRUE or text in ROS_FALSE:
        return text in ROS_TRUE
    if len(text) > MAX_NUMBER_CHARS:
        return text
    if _ROS_INT.fullmatch(text):
        sign, digits = (-1, text[1:]) if text[0] == '-' else (1, text.lstrip('+'))
        base = 16 if digits[:2] in ('0x', '0X') else 8 if digits[:1] == '0' and len(digits) > 1 else 10
        value = sign * int(digits, base)
        if -_INT64 <= value < _INT64:
            return value                              # else strtoll's range error: strtod's turn
    if text in _ROS_SPECIAL:
        return _ROS_SPECIAL[text]
    if _ROS_HEX_FLOAT.fullmatch(text):
        mantissa = text.lstrip('+-')[2:].split('p')[0].split('P')[0]
        value = float.fromhex(text if 'p' in text.lower() else text + 'p0')
    elif _ROS_FLOAT.fullmatch(text):
        mantissa = text.lstrip('+-').split('e')[0].split('E')[0]
        if mantissa.lower().startswith(('inf', 'nan')):
            return float(text.split('(')[0])
        value = float(text)
    else:
        return text
    nonzero = any(c not in '0.xX' for c in mantissa)
    if math.isinf(value) or (nonzero and abs(value) < sys.float_info.min):
        return text                                   # strtod's range error (overflow, underflow): a string
    return value


class _RosResolver(Resolver):
    """YAML 1.1's resolution for everything but plain scalars with a value: those get rcl's types."""

    def resolve(self, kind, value, implicit):
        if kind is ScalarNode and implicit[0] and value:      # '' (no value at all) stays null
            return _ROS_SCALAR
        return Resolver.resolve(self, kind, value, implicit)


class _RosConstructor(_Constructor):
    """This module's constructor with rcl's plain-scalar types (:func:`ros_scalar`)."""

    def construct_ros_scalar(self, node):
        return ros_scalar(node.value)

    def construct_mapping(self, node, deep=False):
        for key, _ in node.value:                     # rcl's keys are names: strings, whatever they look like
            if isinstance(key, ScalarNode) and key.tag == _ROS_SCALAR:
                key.tag = 'tag:yaml.org,2002:str'
        return super().construct_mapping(node, deep)


_RosConstructor.add_constructor(_ROS_SCALAR, _RosConstructor.construct_ros_scalar)


class RosPyLoader(_RosConstructor, _RosResolver, PyLoader):
    """:class:`PyLoader` typing plain scalars as rcl does (a ROS 2 parameters file).

    Parameters
    ----------
    text : str
        The document.
    """


if CLoader is not None:
    class RosCLoader(_RosConstructor, _RosResolver, CLoader):
        """:class:`CLoader` typing plain scalars as rcl does (a ROS 2 parameters file).

        Parameters
        ----------
        text : str
            The document.
        """
else:
    RosCLoader = None
ROS_LOADERS = tuple(c for c in (RosCLoader, RosPyLoader) if c is not None)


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
        One of :data:`LOADERS` (libyaml's when PyYAML has it), or of :data:`ROS_LOADERS` for a ROS 2
        parameters file (plain scalars typed as rcl types them).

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
