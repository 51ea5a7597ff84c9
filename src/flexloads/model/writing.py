"""Writing a model, or any nested table of TOML values, to TOML text.

tomllib only reads TOML. tomli-w writes it, but puts every array entry on a line of its
own and arrays of tables inline, which makes a section table of a few hundred numbers
unreadable; the model's shape is fixed and small, so it is written here directly.
Numbers are written with ``repr`` so that reading the file back gives the same floats.
`to_toml` writes any nested dict (the test suite writes invalid models with it);
`model_to_toml` a validated model, through it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from flexloads.model.schema import Aircraft

_PER_LINE = 6
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _string(text: str) -> str:
    # A TOML basic string: quote, backslash and the control characters (DEL included,
    # which TOML forbids unescaped) escaped, everything else as it is.
    out = ['"']
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _key(key: str) -> str:
    return key if _BARE_KEY.match(key) else _string(key)


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, Mapping):  # a table inside an array: inline
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        items = [_value(v) for v in value]
        if len(items) <= _PER_LINE:
            return "[" + ", ".join(items) + "]"
        rows = [", ".join(items[i : i + _PER_LINE]) for i in range(0, len(items), _PER_LINE)]
        return "[\n" + ",\n".join("    " + row for row in rows) + ",\n]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def _is_table(value: Any) -> bool:
    return isinstance(value, Mapping)


def _is_table_array(value: Any) -> bool:
    return isinstance(value, list | tuple) and bool(value) and all(_is_table(v) for v in value)


def _table(lines: list[str], name: str, data: Mapping[str, Any], header: str | None) -> None:
    if header is not None:
        lines.extend(["", header])
    for key, value in data.items():
        if not (_is_table(value) or _is_table_array(value)):
            lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in data.items():
        path = f"{name}.{_key(key)}" if name else _key(key)
        if _is_table(value):
            _table(lines, path, value, f"[{path}]")
        elif _is_table_array(value):
            for item in value:
                _table(lines, path, item, f"[[{path}]]")


def model_to_toml(aircraft: Aircraft, comment: str = "") -> str:
    """The text of a model file that reads back as `aircraft`.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.
    comment : str, optional
        Text put at the top of the file as ``#`` comment lines.

    Returns
    -------
    str
        TOML text.
    """
    data = aircraft.model_dump(mode="python", exclude_none=True)
    if not data.get("monitoring_stations"):  # none: the key's default, left out
        data.pop("monitoring_stations", None)
    for component in data["components"]:
        sections = component["sections"]
        for key, column in sections.items():
            # A column with one value for every section reads better as that value.
            if key != "station" and len(set(column)) == 1:
                sections[key] = column[0]
    return to_toml(data, comment)


def to_toml(data: Mapping[str, Any], comment: str = "") -> str:
    """The TOML text of a nested table: plain keys first, then each sub-table.

    Parameters
    ----------
    data : mapping of str to value
        Values: bool, int, float (NaN and ±inf included), str, lists and tuples of values,
        and mappings (a sub-table; a list of mappings is an array of tables, a mapping
        inside a list of other values an inline table). Arrays of more than six values are
        written six to a line.
    comment : str, optional
        Text put at the top as ``#`` comment lines.

    Returns
    -------
    str
        TOML text that `tomllib.loads` reads back as `data` (tuples as lists).

    Raises
    ------
    TypeError
        For a value of another type.
    """
    lines = [f"# {line}".rstrip() for line in comment.splitlines()]
    _table(lines, "", data, None)
    return "\n".join(lines).lstrip("\n") + "\n"
