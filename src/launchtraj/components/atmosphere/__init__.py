"""Atmosphere components: exponential and standard atmospheres, Mach number."""
