"""Conversions between the spherical rotating state and the inertial Cartesian state."""
