"""Propulsion components: thrust and mass flow."""
