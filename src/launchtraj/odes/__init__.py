"""ODE groups assembled from the components, one per phase kind."""
