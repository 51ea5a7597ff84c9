"""Stability of the aeroelastic system, above the equations of motion: one root criterion
(`roots`), flutter sweeps of a clamped component or the restrained aircraft (`flutter`),
static divergence (`divergence`) and the free, trimmed aircraft's sweep (`free_aircraft`)."""
