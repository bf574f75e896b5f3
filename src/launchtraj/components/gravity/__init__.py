"""Gravity components."""
