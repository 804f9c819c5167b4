"""A small declarative schema for the parameter blocks of experiments.yaml.

Systems and algorithms declare their parameters as ``{name: Field(...)}``; the spec loader
checks every key and type against it and fills defaults, so a typo in a YAML key is an error
that names the key instead of a silently ignored setting.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

_PI_RE = re.compile(r"^\s*(?P<sign>-)?\s*(?P<coef>\d+(\.\d*)?)?\s*\*?\s*pi\s*(/\s*(?P<div>\d+(\.\d*)?))?\s*$")


class FieldError(ValueError):
    """A value that does not fit its field. ``path``: where, as dotted keys relative to the caller's
    mapping (e.g. ``agent.params.tau``; empty when the caller knows); the spec loader adds the file and
    the experiment's YAML path before it."""

    def __init__(self, message: str, path: str = ""):
        super().__init__(f"{path}: {message}" if path else message)
        self.message, self.path = message, path

    def under(self, key: str) -> FieldError:
        """The same error one mapping further out (``key`` prefixed to its path)."""
        return FieldError(self.message, f"{key}.{self.path}" if self.path else key)


def parse_angle(value: Any) -> float:
    """A number, or a string such as ``pi``, ``-pi/2``, ``2*pi`` (no eval: a fixed pattern)."""
    if isinstance(value, bool):
        raise FieldError(f"expected a number or a multiple of 'pi', got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        m = _PI_RE.match(value)
        if m:
            coef = float(m["coef"]) if m["coef"] else 1.0
            div = float(m["div"]) if m["div"] else 1.0
            return (-1.0 if m["sign"] else 1.0) * coef * math.pi / div
    raise FieldError(f"expected a number or a multiple of 'pi' such as 'pi/2', got {value!r}")


def _check_type(kind: str, value: Any) -> Any:
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise FieldError(f"expected an integer, got {value!r}")
        return value
    if kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FieldError(f"expected a number, got {value!r}")
        return float(value)
    if kind == "angle":
        return parse_angle(value)
    if kind == "str":
        if not isinstance(value, str):
            raise FieldError(f"expected a string, got {value!r}")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise FieldError(f"expected true or false, got {value!r}")
        return value
    if kind.startswith("list[") and kind.endswith("]"):
        inner = kind[5:-1]
        if not isinstance(value, list):
            raise FieldError(f"expected a list of {inner}, got {value!r}")
        out = []
        for i, item in enumerate(value):
            try:
                out.append(_check_type(inner, item))
            except FieldError as err:
                raise FieldError(f"item {i}: {err}") from None
        return out
    raise AssertionError(f"unknown field kind {kind}")


@dataclass(frozen=True)
class Field:
    """One parameter: its type, default, and whether a profile may change it (a size)."""

    kind: str
    default: Any = None
    required: bool = False
    size: bool = False
    choices: tuple | None = None
    length: int | None = None
    check: Callable[[Any], Any] | None = None
    doc: str = ""
    added: bool = False  # added to a schema after runs were stored: left out of the run id at its default

    def validate(self, value: Any) -> Any:
        """The value checked and normalised (its type's or ``check``'s rule); FieldError when it does not fit."""
        if self.check is not None:
            return self.check(value)
        value = _check_type(self.kind, value)
        if self.choices is not None and value not in self.choices:
            raise FieldError(f"expected one of {', '.join(map(str, self.choices))}, got {value!r}")
        if self.length is not None and len(value) != self.length:
            raise FieldError(f"expected {self.length} items, got {len(value)}")
        return value


Schema = dict[str, Field]


def resolve_params(schema: Schema, given: dict, where: str) -> dict:
    """Check ``given`` against ``schema`` and return it with defaults filled.

    Raises ``FieldError`` whose ``path`` is the offending key (relative to ``where``'s parent).
    """
    if not isinstance(given, dict):
        raise FieldError(f"expected a mapping, got {given!r}", where)
    out = {}
    for key in given:
        if key not in schema:
            known = ", ".join(sorted(schema)) or "(none)"
            raise FieldError(f"unknown key; expected one of: {known}", f"{where}.{key}")
    for key, field in schema.items():
        if key in given:
            try:
                out[key] = field.validate(given[key])
            except FieldError as err:
                raise err.under(key).under(where) from None
        elif field.required:
            raise FieldError(f"required key is missing ({field.doc or field.kind})", f"{where}.{key}")
        else:
            out[key] = field.default
    return out


DECLARED: dict[tuple[str, str], Schema] = {}
"""The parameter schemas of every algorithm and system by (block, name): ("agent", algo) from each job class
(algorithms.Algorithm.__init_subclass__), ("system", name) from envs.registry.register. identity.py reads them here, so
that the run id depends on the declarations, not on the code that runs them."""


def declare(block: str, name: str, params: Schema) -> None:
    """Register the params schema of ``name`` in ``block`` ('agent' or 'system'), which run ids read."""
    DECLARED[(block, name)] = params


def declared(block: str, name: str) -> Schema:
    """The schema of ``name`` in ``block`` ('agent' or 'system'); a KeyError naming what is declared when unknown."""
    try:
        return DECLARED[(block, name)]
    except KeyError:
        known = (
            ", ".join(sorted(n for b, n in DECLARED if b == block))
            or "(none yet: importing ctlrl.algorithms declares them)"
        )
        raise KeyError(f"no {block} {name!r} is declared; declared: {known}") from None
