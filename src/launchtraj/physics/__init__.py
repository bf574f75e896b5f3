"""Pure numpy kernels: each returns values and analytic partials, complex-step safe."""
