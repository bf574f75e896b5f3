"""OpenMDAO components: thin, vectorized wrappers over the kernels in launchtraj.physics."""
