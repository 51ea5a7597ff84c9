"""Model variants for parametric studies: new, validated models derived from a model."""

from __future__ import annotations

import numpy as np

from flexloads.model.loading import parse_model
from flexloads.model.schema import Aircraft

STUDIED_KINDS = ("wing", "horizontal_tail")


def with_elastic_axis_offset(
    aircraft: Aircraft,
    offset: float,
    kinds: tuple[str, ...] = STUDIED_KINDS,
    carry: tuple[str, ...] = (),
) -> Aircraft:
    """The model with the e.a of every wing and horizontal tail at `offset` from its r.a.

    The paper's Table 2 study: case 1 is −0.030 m (30 mm ahead of the r.a), case 2 zero,
    case 3 +0.030 m (behind), on every such surface, left and right alike (chordwise
    offsets are positive aft on both sides; docs/theory.md).

    Parameters
    ----------
    aircraft : Aircraft
        The model.
    offset : float
        Chordwise e.a offset, positive aft of the r.a (m), the same for every section.
    kinds : tuple of str, optional
        Component kinds to change.
    carry : tuple of str, optional
        What moves with the e.a, by the same chordwise shift: ``"cg"`` the sections' c.g.,
        ``"ac"`` the strips' aerodynamic centres. Default nothing (the paper's study). With
        ``"ac"`` only the c.g.-to-e.a arm changes, with ``"cg"`` only the a.c.-to-e.a arm:
        the two effects of the offset, separated. Point masses (engines) never move: with
        both, the sections are shifted but an engine's arm to the e.a still changes.

    Returns
    -------
    Aircraft
        A new, validated model.

    Raises
    ------
    ValueError
        If the offset is not finite or lies farther from the r.a than the largest chord of a
        changed component with strips.
    """
    unknown = set(carry) - {"cg", "ac"}
    if unknown:
        raise ValueError(f"carry takes 'cg' and 'ac', not {sorted(unknown)}")
    if not np.isfinite(offset):
        raise ValueError(f"the e.a offset must be finite, got {offset}")
    data = aircraft.model_dump(mode="python", exclude_none=True)
    for component in data["components"]:
        if component["kind"] not in kinds:
            continue
        strips = component.get("strips")
        if strips is not None:
            chord = float(np.max(strips["chord"]))
            if abs(offset) > chord:
                raise ValueError(f"an e.a {offset:g} m from the r.a lies outside the chord of "
                                 f"{component['name']} ({chord:g} m at the most)")  # fmt: skip
        sections = component["sections"]
        shift = offset - np.asarray(sections.get("ea_offset", 0.0), dtype=float)
        sections["ea_offset"] = float(offset)
        if "cg" in carry:
            sections["cg_offset"] = (np.asarray(sections["cg_offset"]) + shift).tolist()
        if "ac" in carry and component.get("strips") is not None:
            # Strips have their own stations: the shift is the section's, interpolated.
            strips = component["strips"]
            at = np.interp(strips["station"], sections["station"],
                           np.broadcast_to(shift, np.shape(sections["station"])))  # fmt: skip
            strips["ac_offset"] = (np.asarray(strips["ac_offset"]) + at).tolist()
    return parse_model(data, aircraft.name)
