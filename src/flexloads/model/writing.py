"""Writing a validated model back to a TOML model file.

tomllib only reads TOML. tomli-w writes it, but puts every array entry on a line of its
own and arrays of tables inline, which makes a section table of a few hundred numbers
unreadable; the model's shape is fixed and small, so it is written here directly.
Numbers are written with ``repr`` so that reading the file back gives the same floats.
"""

from __future__ import annotations

import json
from typing import Any

from flexloads.model.schema import Aircraft

_PER_LINE = 6


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # a TOML basic string
    if isinstance(value, list | tuple):
        items = [_value(v) for v in value]
        if len(items) <= _PER_LINE:
            return "[" + ", ".join(items) + "]"
        rows = [", ".join(items[i : i + _PER_LINE]) for i in range(0, len(items), _PER_LINE)]
        return "[\n" + ",\n".join("    " + row for row in rows) + ",\n]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def _is_table(value: Any) -> bool:
    return isinstance(value, dict)


def _is_table_array(value: Any) -> bool:
    return isinstance(value, list | tuple) and bool(value) and all(_is_table(v) for v in value)


def _table(lines: list[str], name: str, data: dict[str, Any], header: str | None) -> None:
    if header is not None:
        lines.extend(["", header])
    for key, value in data.items():
        if not (_is_table(value) or _is_table_array(value)):
            lines.append(f"{key} = {_value(value)}")
    for key, value in data.items():
        path = f"{name}.{key}" if name else key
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
    for component in data["components"]:
        sections = component["sections"]
        for key, column in sections.items():
            # A column with one value for every section reads better as that value.
            if key != "station" and len(set(column)) == 1:
                sections[key] = column[0]
    lines = [f"# {line}".rstrip() for line in comment.splitlines()]
    _table(lines, "", data, None)
    return "\n".join(lines).lstrip("\n") + "\n"
