"""Structural loads at the stations of every component: summation of forces (SFM) and mode
displacement (MDM); sign convention and definitions in docs/loads.md."""

from flexloads.loads.displacement import displacement_loads
from flexloads.loads.linear import LinearLoads, linear_loads
from flexloads.loads.steady import trim_loads
from flexloads.loads.summation import (
    LoadModel,
    StationLoads,
    build_load_model,
    node_accelerations,
    summation_loads,
    total_load,
)

__all__ = [
    "LinearLoads",
    "LoadModel",
    "StationLoads",
    "build_load_model",
    "displacement_loads",
    "linear_loads",
    "node_accelerations",
    "summation_loads",
    "total_load",
    "trim_loads",
]
