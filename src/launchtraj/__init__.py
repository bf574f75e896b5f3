"""launchtraj: the trajectory discipline of launch-vehicle MDAO on OpenMDAO and Dymos."""

from launchtraj.constants import EARTH, G0, Planet

__version__ = "0.1.0"

__all__ = ["EARTH", "G0", "Planet", "__version__"]
