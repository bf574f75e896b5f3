"""Path-constraint components: angle of attack, q alpha, axial acceleration, heat flux."""
