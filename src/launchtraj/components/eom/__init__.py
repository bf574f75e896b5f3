"""Equations of motion, steering (wind-frame forces) and altitude components."""
