"""Type hints and numpydoc on the public API, and docstring cross-references that resolve (issue 22, item 5).

1. Every public function, class and public method (no leading underscore) of the modules in ``SCOPE`` has a
   type hint on every parameter and a return annotation that evaluates (``typing.get_type_hints``), a
   one-line summary, a ``Parameters`` section naming exactly its parameters when it has any, a ``Returns``
   (or ``Yields``) section unless it returns None, and a ``Raises`` section when its body raises. Without
   parameters (a property, ``columns()``) the one-line summary may say what it returns, with its unit. A dataclass
   documents every field in ``Parameters`` or ``Attributes``; a class with its own ``__init__`` documents
   that method's parameters (in the class docstring, or ``__init__``'s). A property has a return annotation
   and a docstring.
2. Every ``:func:``, ``:class:``, ``:mod:``, ``:meth:``, ``:attr:``, ``:data:``, ``:exc:`` and ``:obj:``
   reference in any docstring of the package (all of it, private functions too) names an existing object of
   the right kind, resolved as Sphinx's Python domain does: in the enclosing class, then the module, then as
   a full dotted name; a leading ``.`` is relative to the module's package (``.vessel.Vessel`` in
   ``rollyaw_ros.core.rao`` is ``rollyaw_ros.core.vessel.Vessel``). A file path in a docstring
   (``docs/kalman.md``, ``truth/periodic_truth.py``) exists.
3. docs/architecture.md is true: its layer diagram names every sub-package, the files it names exist, and
   every ``module.py`` ``name(args)`` it quotes is there with those leading parameters.

``STALE_OUT_OF_SCOPE`` lists the references of 2 that are stale in packages another engineer is changing
(app/, ros/, estimation/, identification/): the integrator empties it. An entry that resolves fails the test
(remove it), so the list only shrinks.

``ADDED_ON_MAIN``, ``STALE_ADDED_ON_MAIN`` and ``PATHS_ADDED_ON_MAIN`` name what main gained after this branch was
cut (merge-base 9c77d90) and this change did not annotate or fix: absent before the merge, they are skipped
after it until annotated; an entry that exists and keeps the rules fails the test (remove it).
"""
import ast
import dataclasses
import functools
import importlib
import inspect
import pkgutil
import re
import typing
from pathlib import Path

import rollyaw_ros

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / 'rollyaw_ros'
SCOPE = ('core', 'io', 'strip', 'bem', 'guidance', 'design', 'truth', 'analysis', 'cli', 'app', 'ros', 'estimation',
         'identification')

# Public names of the modules in SCOPE that need not follow rule 1, with the reason.
EXCEPTIONS = {
}

# Modules, or module.name, that main added after this branch was cut and that rule 1 skips until they are annotated.
ADDED_ON_MAIN = {
}
# app/ and ros/, brought into rule 1 module by module (issue 22 item 5): each listed module is skipped until annotated.
APP_ROS_TODO = (
)

# estimation/ and identification/, the same way.
ESTIMATION_TODO = (
)

ADDED_ON_MAIN.update({m: 'not annotated yet (issue 22 item 5)' for m in APP_ROS_TODO + ESTIMATION_TODO})

# Stale references and missing paths in docstrings of modules main added after this branch was cut.
STALE_ADDED_ON_MAIN = {
}
PATHS_ADDED_ON_MAIN = {
}


def _exists(dotted):
    """True when a module, or module.name, of the package exists in this tree."""
    module, _, attr = dotted.rpartition('.')
    if _source_file(dotted).exists():
        return True
    return _source_file(module).exists() and hasattr(importlib.import_module(module), attr)


# Stale references (rule 2) in the packages out of this change's scope: (module, role, target) -> what exists.
STALE_OUT_OF_SCOPE = {
}

ROLE = re.compile(r':(func|class|mod|meth|attr|data|exc|obj):`([^`]+)`')
PATH = re.compile(r'(?<![\w./-])((?:[\w-]+/)+[\w-]+\.(?:py|md|yaml|csv|json|txt|png))\b')
SECTION = re.compile(r'^([A-Z][A-Za-z ]+)\n(-{3,})$', re.M)
ITEM = re.compile(r'^(\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::.*)?$')


def _module_names(packages=None):
    names = []
    for info in pkgutil.walk_packages(rollyaw_ros.__path__, 'rollyaw_ros.'):
        if info.name.endswith('__main__'):
            continue
        if packages is None or info.name.split('.')[1] in packages:
            names.append(info.name)
    return names


def _source_file(name):
    rel = Path(*name.split('.')[1:])
    path = PACKAGE / rel / '__init__.py'
    return path if path.exists() else PACKAGE / rel.with_suffix('.py')


# ---------------------------------------------------------------------------------------------- rule 1

def sections(doc):
    """{section title: its text} of a numpydoc docstring (cleaned), and the text before the first section."""
    doc = inspect.cleandoc(doc)
    heads = [m for m in SECTION.finditer(doc) if len(m.group(2)) >= len(m.group(1)) - 1]
    out = {}
    for i, m in enumerate(heads):
        end = heads[i + 1].start() if i + 1 < len(heads) else len(doc)
        out[m.group(1)] = doc[m.end():end]
    return out, doc[:heads[0].start()] if heads else doc


def documented_names(text):
    """The names listed in a Parameters / Attributes section (``a, b : float`` gives both)."""
    names = set()
    for line in text.splitlines():
        if line and not line[0].isspace():
            m = ITEM.match(line.strip())
            if m:
                names |= {n.strip().lstrip('*') for n in m.group(1).split(',')}
    return names


def _raises(node):
    """True when the function's own body (not a nested function or class) raises an exception."""
    stack = list(node.body)
    while stack:
        n = stack.pop()
        if isinstance(n, ast.Raise) and n.exc is not None:
            return True
        if not isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            stack.extend(ast.iter_child_nodes(n))
    return False


def _ast_index(path):
    out = {}

    def walk(node, prefix):
        for ch in ast.iter_child_nodes(node):
            if isinstance(ch, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                out.setdefault(prefix + ch.name, ch)
                if isinstance(ch, ast.ClassDef):
                    walk(ch, prefix + ch.name + '.')
    walk(ast.parse(path.read_text()), '')
    return out


def _type_checking_names(module):
    """The names a module imports under ``if TYPE_CHECKING:`` (types of lazily imported libraries)."""
    return _type_checking_imports(module.__name__) if module.__name__.startswith('rollyaw_ros.') else {}


@functools.lru_cache(maxsize=None)
def _type_checking_imports(name):
    module = importlib.import_module(name)
    tree = ast.parse(_source_file(name).read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.If) and ast.unparse(node.test) in ('TYPE_CHECKING', 'typing.TYPE_CHECKING'):
            code = compile(ast.Module(body=node.body, type_ignores=[]), module.__file__, 'exec')
            exec(code, {'__name__': module.__name__, '__package__': module.__package__}, names)
    return names


def check_function(func, qualname, node, params_doc=None, is_init=False):
    """The faults of one function against rule 1 (an empty list when it keeps it)."""
    faults = []
    sig = inspect.signature(func)
    params = [p for p in sig.parameters.values() if p.name not in ('self', 'cls')]
    unannotated = [p.name for p in params if p.annotation is inspect.Parameter.empty]
    if unannotated:
        faults.append(f'no type hint on {", ".join(unannotated)}')
    if sig.return_annotation is inspect.Signature.empty:
        faults.append('no return annotation')
    try:
        typing.get_type_hints(func, localns=_type_checking_names(inspect.getmodule(func)))
    except Exception as exc:  # a name in an annotation that does not exist
        faults.append(f'annotation does not evaluate ({type(exc).__name__}: {exc})')
    doc = func.__doc__
    if is_init and params_doc is not None:
        doc = params_doc if not doc or 'Parameters\n' not in inspect.cleandoc(doc) else doc
    if not doc or not doc.strip():
        return faults + ['no docstring']
    secs, head = sections(doc)
    if not is_init and '\n' in head.strip().split('\n\n')[0]:
        faults.append('summary is not one line')
    if params:
        if 'Parameters' not in secs:
            faults.append('no Parameters section')
        else:
            want = {p.name for p in params}
            got = documented_names(secs['Parameters'])
            if want - got:
                faults.append(f'Parameters does not name {", ".join(sorted(want - got))}')
            if got - want:
                faults.append(f'Parameters names {", ".join(sorted(got - want))}, not parameters')
    returns_none = sig.return_annotation in (None, 'None', 'NoReturn', typing.NoReturn)    # NoReturn: it exits
    if params and not is_init and not returns_none and not ({'Returns', 'Yields'} & set(secs)):
        faults.append('no Returns section')
    if node is not None and _raises(node) and 'Raises' not in secs:
        faults.append('raises, but has no Raises section')
    return faults


def _unwrap(member):
    if isinstance(member, (staticmethod, classmethod)):
        return member.__func__
    return member


def public_api_faults(skip=None):
    """Rule 1's faults of the modules in SCOPE, skipping the modules and names in ``skip`` (ADDED_ON_MAIN)."""
    skip = ADDED_ON_MAIN if skip is None else skip
    faults = []
    for name in _module_names(SCOPE):
        if name in skip:
            continue
        module = importlib.import_module(name)
        nodes = _ast_index(_source_file(name))
        for attr, obj in sorted(vars(module).items()):
            if (attr.startswith('_') or getattr(obj, '__module__', None) != name or f'{name}.{attr}' in EXCEPTIONS
                    or f'{name}.{attr}' in skip):
                continue
            where = f'{name}.{attr}'
            if callable(obj) and inspect.isfunction(inspect.unwrap(obj)):       # functools wrappers (lru_cache)
                obj = inspect.unwrap(obj)
            if inspect.isfunction(obj):
                faults += [f'{where}: {f}' for f in check_function(obj, attr, nodes.get(attr))]
            elif inspect.isclass(obj):
                faults += [f'{where}: {f}' for f in check_class(obj, attr, nodes)]
    return faults


def check_class(cls, qualname, nodes):
    if not cls.__doc__ or not cls.__doc__.strip():
        return ['no docstring']
    faults = []
    secs, head = sections(cls.__doc__)
    if '\n' in head.strip().split('\n\n')[0]:
        faults.append('summary is not one line')
    if dataclasses.is_dataclass(cls):
        fields = {f.name for f in dataclasses.fields(cls) if f.init and not f.name.startswith('_')}
        got = documented_names(secs.get('Parameters', '') + secs.get('Attributes', ''))
        if fields - got:
            faults.append(f'fields not in Parameters/Attributes: {", ".join(sorted(fields - got))}')
        try:
            typing.get_type_hints(cls, localns=_type_checking_names(inspect.getmodule(cls)))
        except Exception as exc:
            faults.append(f'field annotation does not evaluate ({type(exc).__name__}: {exc})')
    for mname, member in vars(cls).items():
        if mname.startswith('_') and mname != '__init__':
            continue
        where = f'{mname}'
        if isinstance(member, property):
            func = member.fget
            sig = inspect.signature(func)
            if sig.return_annotation is inspect.Signature.empty:
                faults.append(f'{where}: no return annotation')
            if not func.__doc__:
                faults.append(f'{where}: no docstring')
            continue
        func = _unwrap(member)
        if not inspect.isfunction(func):
            continue
        if mname == '__init__':
            if func.__code__.co_filename == '<string>' or func.__module__ == 'typing':   # dataclasses', Protocol's
                continue
            faults += [f'__init__: {f}' for f in
                       check_function(func, f'{qualname}.__init__', nodes.get(f'{qualname}.__init__'),
                                      params_doc=cls.__doc__, is_init=True)]
            continue
        faults += [f'{where}: {f}' for f in check_function(func, f'{qualname}.{mname}',
                                                             nodes.get(f'{qualname}.{mname}'))]
    return faults


def test_public_functions_have_type_hints_and_numpydoc():
    faults = public_api_faults()
    assert not faults, f'{len(faults)} faults:\n' + '\n'.join(faults)


def test_added_on_main_entries_still_need_their_exemption():
    kept = []
    every = public_api_faults(skip=set())              # once, nothing skipped
    for dotted in list(ADDED_ON_MAIN):
        if not _exists(dotted):                        # before the merge of main: nothing to check
            continue
        module = dotted if _source_file(dotted).exists() else dotted.rpartition('.')[0]
        faults = [f for f in every if f.startswith(dotted + '.') or f.startswith(dotted + ':')
                  or (module == dotted and f.startswith(module))]
        if not faults:
            kept.append(dotted)
    assert not kept, f'these keep rule 1 now: remove them from ADDED_ON_MAIN: {kept}'


def test_the_numpydoc_checks_see_what_they_must():
    def good(x: float, y: int = 1) -> float:
        """Sum.

        Parameters
        ----------
        x, y : float
            Values, m.

        Returns
        -------
        float
            Their sum, m.

        Raises
        ------
        ValueError
            When negative.
        """
        if x < 0:
            raise ValueError('negative')
        return x + y

    def bad(x, y: int = 1):
        """Two
        lines.

        Parameters
        ----------
        x : float
            A value.
        z : float
            Not a parameter.
        """
        if x < 0:
            raise ValueError('negative')
        return x + y

    def tree(f):
        return ast.parse(inspect.cleandoc('\n' + inspect.getsource(f))).body[0]

    assert check_function(good, 'good', tree(good)) == []
    faults = check_function(bad, 'bad', tree(bad))
    assert faults == ['no type hint on x', 'no return annotation', 'summary is not one line',
                      'Parameters does not name y', 'Parameters names z, not parameters', 'no Returns section',
                      'raises, but has no Raises section']


# ---------------------------------------------------------------------------------------------- rule 2

def _docstrings(path):
    """(docstring, enclosing class name or None) of the module and every class and function in it."""
    tree = ast.parse(path.read_text())
    found = [(ast.get_docstring(tree, clean=False), None)]

    def walk(node, cls):
        for ch in ast.iter_child_nodes(node):
            if isinstance(ch, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                inner = ch.name if isinstance(ch, ast.ClassDef) and cls is None else cls
                found.append((ast.get_docstring(ch, clean=False), inner))
                walk(ch, inner)
    walk(tree, None)
    return [(d, c) for d, c in found if d]


def _instance_attribute(cls, name):
    """True when ``name`` is a field or an attribute the class's own code assigns (``self.name = ...``)."""
    for klass in cls.__mro__:
        if name in getattr(klass, '__annotations__', {}) or name in getattr(klass, '__dataclass_fields__', {}):
            return True
        try:
            src = inspect.getsource(klass)
        except (OSError, TypeError):
            continue
        if re.search(rf'self\.{re.escape(name)}\s*(:[^=\n]*)?=[^=]', src):
            return True
    return False


_ABSENT = object()
_ATTRIBUTE = object()


def lookup(dotted):
    """The object of a full dotted name, ``_ATTRIBUTE`` for an instance attribute, or ``_ABSENT``."""
    parts = dotted.split('.')
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module('.'.join(parts[:i]))
        except ImportError:
            continue
        for part in parts[i:]:
            if inspect.isclass(obj) and not hasattr(obj, part):
                return _ATTRIBUTE if part is parts[-1] and _instance_attribute(obj, part) else _ABSENT
            obj = getattr(obj, part, _ABSENT)
            if obj is _ABSENT:
                return _ABSENT
        return obj
    return _ABSENT


KINDS = {'mod': inspect.ismodule, 'class': inspect.isclass, 'exc': inspect.isclass,
         'func': callable, 'meth': callable}


def resolve(role, target, module, cls):
    """The object a reference names (Sphinx's search order, module docstring), or ``_ABSENT``."""
    name = target.split('<')[-1].rstrip('>').strip().lstrip('~').removesuffix('()')
    package = module if _source_file(module).name == '__init__.py' else module.rsplit('.', 1)[0]
    if name.startswith('.'):
        name = name[1:]
        candidates = [f'{module}.{cls}.{name}'] * bool(cls) + [f'{module}.{name}', f'{package}.{name}']
    else:
        candidates = [f'{module}.{cls}.{name}'] * bool(cls) + [f'{module}.{name}', name]
    for candidate in candidates:
        obj = lookup(candidate)
        if obj is _ABSENT:
            continue
        kind = KINDS.get(role)
        if kind is not None and (obj is _ATTRIBUTE or not kind(obj)):
            continue
        return obj
    return _ABSENT


def stale_references():
    """{(module, role, target)} of every reference in the package's docstrings that does not resolve."""
    stale = set()
    for name in _module_names():
        for doc, cls in _docstrings(_source_file(name)):
            for role, target in ROLE.findall(doc):
                if resolve(role, target, name, cls) is _ABSENT:
                    stale.add((name, role, target))
    return stale


def test_every_docstring_cross_reference_resolves():
    stale = stale_references()
    allowed = set(STALE_OUT_OF_SCOPE) | set(STALE_ADDED_ON_MAIN)
    new = sorted(stale - allowed)
    fixed = sorted(k for k in allowed - stale if _exists(k[0]))
    assert not new, 'stale references (module, role, target):\n' + '\n'.join(map(str, new))
    assert not fixed, ('these resolve now: remove them from STALE_OUT_OF_SCOPE / STALE_ADDED_ON_MAIN:\n'
                       + '\n'.join(map(str, fixed)))


def test_the_reference_resolver_sees_what_it_must():
    m = 'rollyaw_ros.core.rao'
    assert resolve('class', '~rollyaw_ros.core.vessel.Coefficients', m, None) is not _ABSENT
    assert resolve('class', '.vessel.Coefficients', m, None) is not _ABSENT
    assert resolve('func', 'compute_rao', m, None) is not _ABSENT
    assert resolve('meth', 'Vessel.coefficients', 'rollyaw_ros.core', None) is not _ABSENT
    assert resolve('func', 'load_vessel', 'rollyaw_ros.core', None) is not _ABSENT       # lazy re-export
    assert resolve('attr', 'Z4c', m, 'RAO') is not _ABSENT                               # a dataclass field
    assert resolve('meth', 'describe', 'rollyaw_ros.core.seastate', 'SpectralSea') is not _ABSENT
    for role, target, cls in (('class', 'rollyaw_ros.vessel.Coefficients', None),        # before the rename
                              ('mod', 'rollyaw_ros.core.spectra', None),
                              ('mod', '.kalman', None),
                              ('class', 'compute_rao', None),                               # a function
                              ('mod', 'rollyaw_ros.core.rao.compute_rao', None),
                              ('func', 'Z4c', 'RAO'),                                       # a field
                              ('attr', 'no_such_field', 'RAO')):
        assert resolve(role, target, m, cls) is _ABSENT, (role, target)


def test_every_path_in_a_docstring_exists():
    missing = []
    for name in _module_names():
        path = _source_file(name)
        for doc, _ in _docstrings(path):
            for p in PATH.findall(doc):
                if not any((base / p).exists() for base in (ROOT, PACKAGE, ROOT / 'test')):
                    missing.append((name, p))
    new = sorted(set(missing) - set(PATHS_ADDED_ON_MAIN))
    fixed = sorted(k for k in set(PATHS_ADDED_ON_MAIN) - set(missing) if _exists(k[0]))
    assert not new, '\n'.join(f'{m}: {p}' for m, p in new)
    assert not fixed, f'these exist now: remove them from PATHS_ADDED_ON_MAIN: {fixed}'


# ---------------------------------------------------------------------------------------------- rule 3

ARCHITECTURE = ROOT / 'docs' / 'architecture.md'


def test_the_architecture_diagram_names_every_package():
    text = ARCHITECTURE.read_text()
    block = re.search(r'## Layers\n+```\n(.*?)```', text, re.S)
    assert block, 'docs/architecture.md has no layer diagram'
    shown = set(re.findall(r'^(?:\s*(\w+)/)', block.group(1), re.M))
    shown |= set(re.findall(r'(\w+)/\s', block.group(1)))
    packages = {p.parent.name for p in PACKAGE.glob('*/__init__.py')}
    assert shown == packages, f'missing {sorted(packages - shown)}, not packages {sorted(shown - packages)}'


def _existing(path):
    if '<' in path:
        return True
    if '/' not in path:                                # a module of the package named in its row
        return bool(list(PACKAGE.glob(f'*/{path}'))) or (ROOT / 'test' / path).exists()
    return any((base / path).exists() for base in (PACKAGE, ROOT, ROOT / 'test'))


def test_the_files_the_architecture_doc_names_exist():
    text = ARCHITECTURE.read_text()
    missing = [p for p in re.findall(r'`((?:[\w<>-]+/)*[\w<>-]+\.py)(?:::\w+)?`', text) if not _existing(p)]
    assert not missing, f'docs/architecture.md names files that do not exist: {missing}'
    for test_file, test_name in re.findall(r'`(test_\w+\.py)::(\w+)`', text):
        assert f'def {test_name}(' in (ROOT / 'test' / test_file).read_text(), (test_file, test_name)


def test_the_names_the_architecture_doc_quotes_exist():
    text = ARCHITECTURE.read_text()
    quoted = re.findall(r'`((?:\w+/)+\w+)\.py` `(\w+)(?:\(([^)`]*)\))?', text)
    assert len(quoted) >= 5
    for path, name, args in quoted:
        module = importlib.import_module('rollyaw_ros.' + path.replace('/', '.'))
        assert hasattr(module, name), f'{path}.py has no {name}'
        wanted = [a.strip() for a in args.split(',') if a.strip()]
        if wanted and wanted[0][0].islower():
            params = list(inspect.signature(getattr(module, name)).parameters)
            assert params[:len(wanted)] == wanted, f'{path}.py {name}({", ".join(params)}), the doc says {args}'


# README's layout rows of the packages out of this change's scope that are not true yet: the integrator empties it
# (main's README already names these modules: after the merge the rows are true and the entries can go).
LAYOUT_OUT_OF_SCOPE = {
}


def test_the_readme_layout_names_every_module_that_exists():
    text = (ROOT / 'README.md').read_text()
    rows = dict(re.findall(r'^\| `rollyaw_ros/(\w+)/` \| (.*)\|$', text, re.M))
    packages = {p.parent.name for p in PACKAGE.glob('*/__init__.py')}
    assert set(rows) == packages, f'layout rows {sorted(rows)}, packages {sorted(packages)}'
    faults = {}
    for package, row in rows.items():
        named = set(re.findall(r'`(\w+\.py)`', row))
        modules = {p.name for p in (PACKAGE / package).glob('*.py')} - {'__init__.py'}
        if '<group>_cmd.py' in row:                   # cli: the pattern names the sub-command modules
            named |= {m for m in modules if m.endswith('_cmd.py')}
        elsewhere = {n for n in named - modules if not list(PACKAGE.glob(f'*/{n}'))}
        if elsewhere or modules - named:
            faults[package] = f'names {sorted(elsewhere)} that do not exist, not {sorted(modules - named)}'
    assert set(faults) <= set(LAYOUT_OUT_OF_SCOPE), {k: v for k, v in faults.items() if k not in LAYOUT_OUT_OF_SCOPE}
