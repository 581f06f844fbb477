"""YAML to plain Python values, remembering where every key and value stood.

PyYAML's safe loader builds the node tree; we walk it ourselves so that we can reject duplicate
keys (which ``safe_load`` silently overwrites), bound the work an alias bomb can cause, and map
every value back to its line and column for error messages.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from . import files
from .errors import Location, SpecError

Path_ = tuple  # a path into the document: ('joints', 2, 'mass')

MAX_NODES = 200_000  # values after alias expansion; a real spec has a few hundred
MAX_DEPTH = 50
MAX_BYTES = 10 * 1024 * 1024


@dataclass
class Document:
    """A parsed YAML file: its data and where each part of it came from."""

    file: str
    data: object
    values: dict[Path_, tuple[int, int]] = field(default_factory=dict)
    keys: dict[Path_, tuple[int, int]] = field(default_factory=dict)

    def where(self, path: Path_, *, key: bool = False) -> Location:
        """The best location for ``path``: its key or value, else the nearest enclosing value."""
        path = tuple(path)
        table = self.keys if key else self.values
        while path not in table and path:
            if not key and path in self.keys:
                break
            path = path[:-1]
        line, col = table.get(path) or self.keys.get(path) or self.values.get((), (1, 1))
        return Location(self.file, line, col)

    def error(self, path: Path_, message: str, *, key: bool = False) -> SpecError:
        return SpecError(self.where(path, key=key), message, dotted(path))


_PLAIN_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def dotted(path: Path_) -> str | None:
    """('joints', 2, 'mass') -> 'joints[2].mass'."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        elif not _PLAIN_KEY.fullmatch(part):  # quoted, so that odd keys cannot break the line
            out += f"[{part!r}]"
        else:
            out += f".{part}" if out else part
    return out or None


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


class _Walker:
    def __init__(self, doc: Document, constructor: yaml.constructor.SafeConstructor):
        self.doc = doc
        self.constructor = constructor
        self.count = 0

    def value(self, node: yaml.Node, path: Path_) -> object:
        self.count += 1
        if self.count > MAX_NODES:
            where = Location(self.doc.file, *_mark(node))
            raise SpecError(where, f"the document has more than {MAX_NODES} values, counting what aliases repeat (an alias bomb?)")
        if len(path) > MAX_DEPTH:
            raise SpecError(Location(self.doc.file, *_mark(node)), f"nested deeper than {MAX_DEPTH} levels")
        self.doc.values.setdefault(path, _mark(node))
        if isinstance(node, yaml.MappingNode):
            return self.mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            return [self.value(item, path + (i,)) for i, item in enumerate(node.value)]
        try:
            return self.constructor.construct_object(node, deep=True)
        except yaml.YAMLError as exc:
            raise self.doc.error(path, f"bad scalar: {getattr(exc, 'problem', exc)}") from None

    def mapping(self, node: yaml.MappingNode, path: Path_) -> dict:
        self.constructor.flatten_mapping(node)  # resolves YAML merge keys (<<)
        out: dict = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise SpecError(Location(self.doc.file, *_mark(key_node)), "a key must be a plain name", None)
            key = self.constructor.construct_object(key_node)
            if not isinstance(key, str):
                key = str(key)
            key_path = path + (key,)
            if key in out:
                first = self.doc.keys[key_path]
                raise SpecError(
                    Location(self.doc.file, *_mark(key_node)),
                    f"duplicate key {key!r} (first given at line {first[0]})",
                    dotted(key_path),
                )
            self.doc.keys[key_path] = _mark(key_node)
            out[key] = self.value(value_node, key_path)
        return out


def parse_yaml(text: str, file: str) -> Document:
    """Parse one YAML document; every failure is a SpecError with a location."""
    doc = Document(file=file, data=None)
    try:
        loader = yaml.SafeLoader(text)  # checks for unprintable characters at once
    except yaml.reader.ReaderError as exc:
        raise _reader_error(exc, text, file) from None
    try:
        node = loader.get_single_node()
        if node is None:
            raise SpecError(Location(file, 1, 1), "the file is empty (expected a robot spec mapping)")
        doc.data = _Walker(doc, loader).value(node, ())
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = Location(file, mark.line + 1, mark.column + 1) if mark else Location(file)
        raise SpecError(loc, f"YAML syntax: {exc.problem or exc.context}") from None
    except yaml.reader.ReaderError as exc:
        raise _reader_error(exc, text, file) from None
    except yaml.YAMLError as exc:
        raise SpecError(Location(file), f"YAML: {exc}") from None
    except RecursionError:
        raise SpecError(Location(file), f"nested too deeply (at most {MAX_DEPTH} levels)") from None
    finally:
        loader.dispose()
    return doc


def _reader_error(exc: yaml.reader.ReaderError, text: str, file: str) -> SpecError:
    before = text[: exc.position]
    line, column = before.count("\n") + 1, exc.position - (before.rfind("\n") + 1) + 1
    return SpecError(Location(file, line, column), f"YAML: character #x{exc.character:04x} is not allowed in YAML text")


def read_text(path: str | Path, max_bytes: int = MAX_BYTES, what: str = "a spec") -> str:
    return files.read_text(path, max_bytes, what)
