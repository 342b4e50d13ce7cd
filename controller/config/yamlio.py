"""Reading YAML files and applying ``--set`` overrides, with errors that name file and key."""

from __future__ import annotations

import difflib
import math
import re
import stat
import typing
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError
from yaml.composer import Composer
from yaml.constructor import SafeConstructor
from yaml.resolver import Resolver

from controller.errors import InputError

M = TypeVar("M", bound=BaseModel)


class KeyedError(ValueError):
    """A validator's error that knows the dotted key it is about (a model-level check)."""

    def __init__(self, key: str, problem: str) -> None:
        super().__init__(problem)
        self.key = key
        self.problem = problem


MAX_FILE_BYTES = 2_000_000  # a config or pose file is a few KB; refuse what cannot be one
MAX_NODES = 200_000  # YAML nodes after aliases are expanded (the alias bomb is ~1e9)
MAX_DEPTH = 64  # nesting levels: a config has under 10; Python's own recursion ends near 1000


class _DuplicateKey(yaml.MarkedYAMLError):
    """A mapping names the same key twice (PyYAML would keep the last silently)."""

    def __init__(self, key: str, mark: yaml.Mark | None, path: str = "") -> None:
        super().__init__(problem=f"key {key!r} given twice", problem_mark=mark)
        self.key = key
        self.path = path or key  # dotted, from the top of the document


class _TooBig(yaml.YAMLError):
    """The document expands (through aliases) to more nodes than any config has, or nests
    deeper than any config does."""


if yaml.__with_libyaml__:  # libyaml's scanner and parser (C), PyYAML's composer (Python)
    from yaml._yaml import CParser as _Parser

    class _Base(Composer, _Parser, SafeConstructor, Resolver):
        """The safe loader on libyaml's events, composed in Python (so the checks below
        see every node): 4x faster than the pure-Python parser on a pose file."""

        def __init__(self, stream: str) -> None:
            _Parser.__init__(self, stream)
            Composer.__init__(self)
            SafeConstructor.__init__(self)
            Resolver.__init__(self)

else:  # pragma: no cover - PyYAML built without libyaml
    _Base = yaml.SafeLoader  # type: ignore[misc,assignment]


class StrictLoader(_Base):
    """A safe loader that rejects duplicate keys and refuses a document whose aliases would
    expand past :data:`MAX_NODES`, before constructing anything. It reads ``5e-4`` and
    ``1E3`` as numbers, as YAML 1.2 does (YAML 1.1, PyYAML's, wants ``5.0e-4``)."""

    depth = 0

    def compose_node(self, parent: yaml.Node | None, index: int) -> yaml.Node | None:
        """Compose one node; past :data:`MAX_DEPTH` levels of nesting, _TooBig (PyYAML
        recurses once a level: 5000 levels would end in RecursionError)."""
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                raise _TooBig(f"nests deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1

    def get_single_node(self) -> yaml.Node | None:
        """Compose the document, then count its nodes with every alias expanded."""
        node = super().get_single_node()
        if node is not None:
            _expanded_size(node, {})
            _no_duplicate_keys(node, (), set())
        return node

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        """Construct a mapping; a key given twice is an error naming it."""
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                fresh = key not in seen
            except TypeError:  # an unhashable key: the base class says so
                break
            if not fresh:
                raise _DuplicateKey(str(key), key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


# a number in exponent form without a dot, or with an unsigned exponent (YAML 1.2's float)
StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?([0-9][0-9_]*\.?[0-9_]*|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _no_duplicate_keys(node: yaml.Node, path: tuple[str, ...], seen: set[int]) -> None:
    """Raise _DuplicateKey, with its dotted path, for a scalar key written twice in one
    mapping (same tag and text); the constructor still catches keys equal only in value."""
    if id(node) in seen:  # an alias: looked at once
        return
    seen.add(id(node))
    if isinstance(node, yaml.SequenceNode):
        for i, child in enumerate(node.value):
            _no_duplicate_keys(child, (*path, str(i)), seen)
    elif isinstance(node, yaml.MappingNode):
        keys: set[tuple[str, str]] = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag.endswith(":merge"):
                continue
            name = str(key_node.value)
            if (key_node.tag, name) in keys:
                raise _DuplicateKey(name, key_node.start_mark, ".".join((*path, name)))
            keys.add((key_node.tag, name))
            _no_duplicate_keys(value_node, (*path, name), seen)


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    """Nodes under ``node`` with aliases expanded (memoized: linear in the document)."""
    done = memo.get(id(node))
    if done is not None:
        return done
    memo[id(node)] = 1  # a recursive alias counts once; the constructor handles recursion
    size = 1
    if isinstance(node, yaml.SequenceNode):
        size += sum(_expanded_size(child, memo) for child in node.value)
    elif isinstance(node, yaml.MappingNode):
        size += sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    if size > MAX_NODES:
        raise _TooBig(f"expands to more than {MAX_NODES} nodes (aliases)")
    memo[id(node)] = size
    return size


def parse_yaml(text: str) -> Any:
    """Parse one YAML document strictly (see :class:`StrictLoader`); raise yaml.YAMLError,
    or ValueError for a value its tag cannot make (``!!float x``)."""
    loader = StrictLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def yaml_problem(exc: Exception) -> str:
    """A one-line description of a YAML parse error."""
    if isinstance(exc, _DuplicateKey):
        mark = exc.problem_mark
        where = f" (line {mark.line + 1})" if mark is not None else ""
        return f"key {exc.key!r} given twice{where}"
    if isinstance(exc, _TooBig):
        return f"not a config: {exc}"
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}" if mark is not None else ""
    if isinstance(exc, yaml.constructor.ConstructorError):
        return f"not valid YAML{where}: {' '.join(str(exc.problem).split())}"
    if not isinstance(exc, yaml.YAMLError):
        return f"not valid YAML{where}: {' '.join(str(exc).split())}"
    return f"not valid YAML{where}"


def read_text_file(path: Path) -> str:
    """The text of ``path``; InputError for a missing, unreadable, non-regular (a FIFO, a
    directory: reading one could block for ever), oversized or non-UTF-8 file."""
    source = str(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise InputError(source, "-", "file not found") from None
    except OSError as exc:
        raise InputError(source, "-", f"cannot read file ({exc.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(source, "-", "not a regular file")
    if info.st_size > MAX_FILE_BYTES:
        raise InputError(source, "-", f"{info.st_size} bytes: larger than {MAX_FILE_BYTES}")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(source, "-", f"cannot read file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(source, "-", f"not UTF-8 text (byte {exc.start})") from None
    return text


def load_yaml(path: Path) -> dict[str, Any]:
    """Read a YAML mapping from ``path``; raise InputError for a file that
    :func:`read_text_file` refuses, malformed YAML or a top level that is not a mapping."""
    source = str(path)
    text = read_text_file(path)
    try:
        data = parse_yaml(text)
    except _DuplicateKey as exc:
        raise InputError(source, exc.path, yaml_problem(exc)) from None
    except (yaml.YAMLError, ValueError, TypeError, OverflowError) as exc:
        raise InputError(source, "-", yaml_problem(exc)) from None
    if not isinstance(data, dict):
        raise InputError(source, "-", "expected a mapping at the top level")
    return data


def apply_overrides(data: dict[str, Any], overrides: Iterable[str]) -> dict[str, Any]:
    """Return a copy of ``data`` with each ``KEY=VALUE`` applied by dotted path.

    VALUE is parsed as YAML, so ``3``, ``0.1``, ``true``, ``[0, 0.2, 0]`` keep their types.
    Keys that do not exist are left for schema validation to reject by name.
    """
    out: dict[str, Any] = _deep_copy(data)
    for item in overrides:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError("--set", item, "expected KEY=VALUE, e.g. fluid.viscosity=0.1")
        try:
            value = parse_yaml(raw)
        except (yaml.YAMLError, ValueError, TypeError, OverflowError) as exc:
            shown = raw if len(raw) <= 60 else f"{raw[:40]}...({len(raw)} characters)"
            raise InputError("--set", key, f"value {shown!r}: {yaml_problem(exc)}") from None
        node: Any = out
        parts = key.split(".")
        for i, part in enumerate(parts[:-1]):
            nxt = _child(node, part)
            if nxt is None:
                nxt = {}
                _assign(node, part, nxt, ".".join(parts[: i + 1]))
            node = nxt
        _assign(node, parts[-1], value, key)
    return out


NUMBER_TYPES = {"float_type": "a number", "int_type": "a whole number"}


def _not_a_number(kind: str, value: Any, msg: str) -> str:
    """What is wrong with ``value`` where a number goes: a boolean (YAML's yes/no/on/off) or
    a string is never taken for one."""
    what = NUMBER_TYPES[kind]
    if isinstance(value, bool):
        return (f"must be {what}, not the boolean {str(value).lower()} (YAML reads "
                "yes/no/on/off/true/false as booleans)")  # fmt: skip
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            return f"must be {what}, not the string {value!r}"
        if not math.isfinite(number):  # YAML reads nan/inf as text (its own are .nan/.inf)
            return f"must be a finite number, not {value!r}"
        return f"must be {what}, not the string {value!r} (quoted, a number is text in YAML)"
    if kind == "int_type" and isinstance(value, float):
        return f"must be an integer (no decimal point), not {value!r}"
    return msg


def validate(model: type[M], data: dict[str, Any], source: str) -> M:
    """Parse ``data`` into ``model``; the first error becomes an InputError naming its key."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        first = errors[0]
        key = dotted(first["loc"])
        msg = first["msg"].removeprefix("Value error, ")  # pydantic's prefix for a validator's
        cause = first.get("ctx", {}).get("error")
        if isinstance(cause, KeyedError):
            key = ".".join(k for k in (key, cause.key) if k)
            msg = cause.problem
        if first["type"] == "extra_forbidden":
            msg = "unknown key" + _suggestion(model, first["loc"])
        elif first["type"] in NUMBER_TYPES:
            msg = _not_a_number(first["type"], first.get("input"), msg)
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise InputError(source, key or "-", f"{msg}{more}") from None


def validate_with_overrides(
    model: type[M], data: dict[str, Any], overrides: Iterable[str], source: str
) -> M:
    """Parse ``data`` with ``--set`` overrides applied. An error that the file alone does
    not have is blamed on ``--set`` (with the key it is about); one the file has, on it."""
    items = tuple(overrides)
    if not items:
        return validate(model, data, source)
    merged = apply_overrides(data, items)
    try:
        return validate(model, merged, source)
    except InputError as exc:
        try:
            validate(model, data, source)
        except InputError:
            raise exc from None  # the file is bad as it stands: name it
        raise InputError("--set", exc.key, exc.problem) from None


def _suggestion(model: type[BaseModel], loc: tuple[int | str, ...]) -> str:
    """`` (did you mean 'x'?)`` for an unknown key close to a known one, else ``""``."""
    owner: Any = model
    for part in loc[:-1]:
        owner = _field_type(owner, part)
        if owner is None:
            return ""
    if not (isinstance(owner, type) and issubclass(owner, BaseModel)):
        return ""
    close = difflib.get_close_matches(str(loc[-1]), list(owner.model_fields), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _field_type(owner: Any, part: int | str) -> Any:
    """The type one location step below ``owner`` (a model field, a tuple or dict item)."""
    if isinstance(owner, type) and issubclass(owner, BaseModel):
        info = owner.model_fields.get(str(part))
        return None if info is None else _unwrap(info.annotation)
    args = [a for a in typing.get_args(owner) if a is not Ellipsis]
    return _unwrap(args[-1]) if args else None


def _unwrap(tp: Any) -> Any:
    """``X`` from ``X | None`` or ``Annotated[X, ...]``."""
    while True:
        if typing.get_origin(tp) is typing.Annotated:
            tp = typing.get_args(tp)[0]
            continue
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1 and typing.get_origin(tp) is not tuple:
            tp = args[0]
            continue
        return tp


def dotted(loc: tuple[int | str, ...]) -> str:
    """Format a pydantic error location as ``a.b[2].c``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _child(node: Any, part: str) -> Any:
    if isinstance(node, dict):
        return node.get(part)
    if isinstance(node, list) and part.isdigit() and int(part) < len(node):
        return node[int(part)]
    return None


def _assign(node: Any, part: str, value: Any, key: str) -> None:
    if isinstance(node, dict):
        node[part] = value
    elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
        node[int(part)] = value
    else:
        raise InputError("--set", key, "cannot set a key inside a non-mapping value")


def _deep_copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_deep_copy(v) for v in value]
    return value
