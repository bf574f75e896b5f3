"""Propulsion components: thrust, mass flow, and core-plus-booster clusters."""
