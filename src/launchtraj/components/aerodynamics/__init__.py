"""Aerodynamic components: dynamic pressure, table coefficients, drag and lift."""
