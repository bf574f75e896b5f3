"""Guidance-law components: pitch and angle of attack per phase (seed section 6.1)."""
