"""YAML text to a tree of located values, and `--set key.path=value` overrides applied to it.

Every value keeps where it came from (file and 1-based line, or the `--set`
text), so that a problem found later can name its source. Floats written
without a dot (`1e-5`) are numbers, as in YAML 1.2.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from ismpc.orchestrator.scenario.types import Problem


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """Safe loader (libyaml when available) that also reads `1e-5` (no dot) as a float."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


@dataclass(frozen=True)
class Origin:
    """Where a value was written: a file and 1-based line, or a `--set` text (line None)."""

    file: str
    line: int | None


@dataclass
class Node:
    """A located value: a scalar, a list of Nodes, or a dict of Nodes (with the keys' origins)."""

    value: Any
    origin: Origin
    key_origins: dict[str, Origin] = field(default_factory=dict)

    @property
    def is_mapping(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)


_PLAIN_TAGS = {yaml.MappingNode: "tag:yaml.org,2002:map",
               yaml.SequenceNode: "tag:yaml.org,2002:seq"}


def _convert(ynode: yaml.Node, file: str, line_known: bool, loader: _Loader,
             problems: list[Problem], path: str, parents: tuple[int, ...] = ()) -> Node:
    origin = Origin(file, ynode.start_mark.line + 1 if line_known else None)

    def bad(message: str) -> Node:
        problems.append(Problem(file, origin.line, path, message))
        return Node(Invalid(), origin)

    if id(ynode) in parents:
        return bad("an alias refers to a value that contains it (recursive YAML)")
    parents = parents + (id(ynode),)
    if type(ynode) in _PLAIN_TAGS and ynode.tag != _PLAIN_TAGS[type(ynode)]:
        return bad(f"unsupported YAML tag {ynode.tag!r}: write a plain mapping or list")
    if isinstance(ynode, yaml.MappingNode):
        try:
            loader.flatten_mapping(ynode)   # `<<: *anchor` merge keys
        except yaml.YAMLError as exc:
            return bad(f"invalid merge key: {getattr(exc, 'problem', None) or exc}")
        out = Node({}, origin)
        for knode, vnode in ynode.value:
            kline = Origin(file, knode.start_mark.line + 1 if line_known else None)
            try:
                key = _scalar(knode, loader)
            except (yaml.YAMLError, ValueError):
                key = Invalid()
            if not isinstance(key, str):
                problems.append(Problem(file, kline.line, path,
                                        f"keys must be plain strings, got {describe(key)}"))
                continue
            sub = f"{path}.{key}" if path else key
            if key in out.value:
                first = out.key_origins[key].line
                problems.append(Problem(file, kline.line, sub,
                                        f"duplicate key (first written at line {first})"))
                continue
            out.value[key] = _convert(vnode, file, line_known, loader, problems, sub, parents)
            out.key_origins[key] = kline
        return out
    if isinstance(ynode, yaml.SequenceNode):
        return Node([_convert(v, file, line_known, loader, problems, f"{path}[{i}]", parents)
                     for i, v in enumerate(ynode.value)], origin)
    try:
        return Node(_scalar(ynode, loader), origin)
    except yaml.YAMLError:
        return bad(f"unsupported YAML tag {ynode.tag!r}: write a plain number, string, "
                   "true/false or null")
    except ValueError as exc:   # e.g. an integer of more than 4300 digits
        return bad(f"unreadable value: {exc}")


class Invalid:
    """Placeholder for a scalar that could not be read (already reported)."""


def _scalar(ynode: yaml.Node, loader: _Loader) -> Any:
    if isinstance(ynode, yaml.MappingNode):
        return {}   # a mapping used as a key: reported as "keys must be strings, got a mapping"
    if isinstance(ynode, yaml.SequenceNode):
        return []
    return loader.construct_object(ynode, deep=True)


def _single_node(text: str) -> yaml.Node | None:
    loader = _Loader(text)   # the reader checks the characters here (yaml.reader.ReaderError)
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


def parse_yaml(text: str, file: str) -> tuple[Node | None, list[Problem]]:
    """Compose a one-document YAML text into a Node tree (None, with problems, if unreadable)."""
    try:
        ynode = _single_node(text)
    except yaml.reader.ReaderError as exc:
        line = text[:exc.position].count("\n") + 1
        return None, [Problem(file, line, "", f"not valid YAML: unacceptable character "
                              f"#x{exc.character:04x} (control characters are not allowed)")]
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        detail = exc.problem or "syntax error"
        if exc.context:
            detail = f"{exc.context}, {detail}"
        return None, [Problem(file, mark.line + 1 if mark else None, "",
                              f"not valid YAML: {detail}")]
    except yaml.YAMLError as exc:
        return None, [Problem(file, None, "", f"not valid YAML: {exc}")]
    if ynode is None:
        return None, [Problem(file, 1, "", "the file is empty: a scenario needs at least "
                              "`robot`, `duration_s` and one of `command` or `footsteps`")]
    problems: list[Problem] = []
    root = _convert(ynode, file, True, _Loader(""), problems, "")
    return root, problems


def describe(value: Any) -> str:
    """How a value reads in a message: `'steep'`, `true`, `null`, `a list`."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, (int, float)):
        return f"{value!r}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, Invalid):
        return "an unreadable value"
    return f"a {type(value).__name__}"


# --set key.path=value ------------------------------------------------------------------------

_PATH_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*)*$")


def parse_key_path(path: str) -> list[str | int] | None:
    """`command[1].vx_mps` -> ['command', 1, 'vx_mps']; None when malformed."""
    if not _PATH_RE.match(path):
        return None
    tokens: list[str | int] = []
    for part in path.split("."):
        name, *indices = part.split("[")
        tokens.append(name)
        tokens.extend(int(i.rstrip("]")) for i in indices)
    return tokens


def format_key_path(tokens: list[str | int]) -> str:
    out = ""
    for tok in tokens:
        out += f"[{tok}]" if isinstance(tok, int) else (f".{tok}" if out else tok)
    return out


def apply_override(root: Node, text: str) -> Problem | None:
    """Apply one `key.path=value` (value read as YAML) to the tree; a Problem when it cannot be."""
    source = f"--set {text}"
    path, sep, value_text = text.partition("=")
    path = path.strip()
    tokens = parse_key_path(path) if sep else None
    if tokens is None:
        return Problem(source, None, "", "expected key.path=value, e.g. mpc.solver=proxqp or "
                       "command[1].vx_mps=0.5")
    origin = Origin(source, None)
    problems: list[Problem] = []
    try:
        ynode = _single_node(value_text)
    except yaml.YAMLError as exc:
        detail = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        return Problem(source, None, path, f"value is not valid YAML: {detail}")
    new = (Node(None, origin) if ynode is None
           else _convert(ynode, source, False, _Loader(""), problems, path))
    if problems:
        return problems[0]
    cur = root
    for depth, tok in enumerate(tokens):
        last = depth == len(tokens) - 1
        here = format_key_path(tokens[:depth]) or "the document"
        if isinstance(tok, str):
            if not cur.is_mapping:
                return Problem(source, None, path, f"cannot set key {tok!r}: {here} is "
                               f"{describe(cur.value)}, not a mapping")
            child = cur.value.get(tok)
            if last:
                cur.value[tok], cur.key_origins[tok] = new, origin
                return None
            if child is None or child.value is None:
                child = Node({} if isinstance(tokens[depth + 1], str) else [], origin)
                cur.value[tok], cur.key_origins[tok] = child, origin
        else:
            if not cur.is_list:
                return Problem(source, None, path, f"cannot index [{tok}]: {here} is "
                               f"{describe(cur.value)}, not a list")
            if tok > len(cur.value):
                return Problem(source, None, path, f"index {tok} is out of range: {here} has "
                               f"{len(cur.value)} entries (index {len(cur.value)} appends one)")
            if tok == len(cur.value):
                cur.value.append(new if last else Node({} if isinstance(tokens[depth + 1], str)
                                                       else [], origin))
            elif last:
                cur.value[tok] = new
            if last:
                return None
            child = cur.value[tok]
        cur = child
    return None
