"""Orbital-element components (osculating Keplerian orbit)."""
