"""The targets file of ``flexloads tune``: measured frequencies and the factors that may move."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from flexloads.model.loading import read_toml, validate_document

Property = Literal["EI", "EI_lateral", "GJ", "k", "mass"]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Target(_Frozen):
    """One measured frequency and the mode it belongs to."""

    frequency_hz: float = Field(gt=0.0, description="Measured frequency (Hz).")
    mode: str | None = Field(
        None,
        description='Label of the mode as printed by flexloads modes, e.g. "First symmetric '
        'W-B"; the mode of that label is paired with the target at every iteration, by its '
        'primary component: "First symmetric H-B" and "First symmetric H-B/F-B" name the same '
        "mode, coupled or not.",
    )
    index: int | None = Field(
        None,
        ge=1,
        description="Row of the mode in flexloads modes on the model before tuning (1-based, "
        "rigid-body modes included); it is followed by its shape (MAC) as the model changes.",
    )
    weight: float = Field(1.0, gt=0.0, description="Weight of the relative error (-).")

    @model_validator(mode="after")
    def _one_pairing(self) -> Target:
        if (self.mode is None) == (self.index is None):
            raise ValueError("give exactly one of mode (a label) or index (a row)")
        return self


class Parameter(_Frozen):
    """A scale factor on one property of some components or point masses."""

    name: str = Field(min_length=1, description="Name of the factor.")
    property: Property = Field(
        description="EI, EI_lateral, GJ or k of the sections; or mass (section masses with "
        "their rotary inertias, or point masses with theirs)."
    )
    components: tuple[str, ...] = Field((), description="Components whose sections it scales.")
    point_masses: tuple[str, ...] = Field((), description="Point masses it scales (mass only).")
    stations: tuple[float, float] | None = Field(
        None, description="Optional region [from, to] along each component's r.a (m)."
    )
    bounds: tuple[float, float] = Field((0.2, 5.0), description="Lower and upper bound (-).")

    @model_validator(mode="after")
    def _check(self) -> Parameter:
        if not self.components and not self.point_masses:
            raise ValueError("components or point_masses: name at least one")
        if self.point_masses and self.property != "mass":
            raise ValueError("point_masses: only a mass factor applies to point masses")
        low, high = self.bounds
        if not 0.0 < low <= 1.0 <= high:
            raise ValueError(f"bounds: need 0 < lower <= 1 <= upper, got [{low}, {high}]")
        if self.stations is not None and not self.stations[0] <= self.stations[1]:
            raise ValueError("stations: from must not exceed to")
        return self


class TuningOptions(_Frozen):
    """How the tuning runs."""

    clamped: str | None = Field(
        None, description="Tune one component clamped at its root (a component test)."
    )
    min_mac: float = Field(
        0.5, gt=0.0, le=1.0, description="Least MAC that pairs a mode with a target (-)."
    )
    tolerance: float = Field(1e-12, gt=0.0, description="Step and cost tolerance (-).")


class TuningSpec(_Frozen):
    """A whole targets file."""

    targets: tuple[Target, ...] = Field(min_length=1, description="Frequencies to match.")
    parameters: tuple[Parameter, ...] = Field(min_length=1, description="Factors that move.")
    options: TuningOptions = Field(TuningOptions(), description="Options.")

    @model_validator(mode="after")
    def _unique(self) -> TuningSpec:
        names = [p.name for p in self.parameters]
        for name in names:
            if names.count(name) > 1:
                raise ValueError(f"parameters[{name}].name: duplicate parameter name")
        return self


def load_targets(path: str | Path) -> TuningSpec:
    """Read and validate a targets file.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    TuningSpec
        Targets, parameters and options.

    Raises
    ------
    ModelError
        For any problem, as one line naming the file and key.
    """
    return validate_document(TuningSpec, read_toml(path), str(path))
