"""Optimization drivers: IPOPT through cyipopt, and a chooser by name.

``make_driver('ipopt')`` is the default for trajectory problems; ``'pyoptsparse-ipopt'`` needs
pyOptSparse (not on PyPI); ``'slsqp'`` (scipy) is a fallback for small problems only.
"""

from __future__ import annotations

import openmdao.api as om
from openmdao.core.driver import Driver

from launchtraj.solvers.ipopt_driver import IPOPT_STATUS_NAMES, IpoptDriver

DRIVER_NAMES = ("ipopt", "pyoptsparse-ipopt", "slsqp")

_PYOPTSPARSE_HINT = (
    "pyOptSparse is not pip-installable from PyPI. Install it from conda-forge "
    "(`conda install -c conda-forge pyoptsparse`, which includes IPOPT) or build it from "
    "https://github.com/mdolab/pyoptsparse; or use make_driver('ipopt'), which needs only the "
    "PyPI package cyipopt-wheels."
)


def make_driver(name: str, **options) -> Driver:
    """Return an optimization driver chosen by name.

    Parameters
    ----------
    name : str
        ``'ipopt'`` (``IpoptDriver``), ``'pyoptsparse-ipopt'`` (``om.pyOptSparseDriver`` with
        ``optimizer='IPOPT'``) or ``'slsqp'`` (``om.ScipyOptimizeDriver`` with
        ``optimizer='SLSQP'``); case-insensitive.
    **options
        Driver options passed to the constructor. ``opt_settings=dict`` is accepted for the
        pyOptSparse and scipy drivers (set as their ``opt_settings`` attribute); for
        ``'ipopt'`` use ``ipopt_options=dict``.

    Returns
    -------
    openmdao.core.driver.Driver

    Raises
    ------
    ValueError
        Unknown name.
    ImportError
        ``'pyoptsparse-ipopt'`` without pyOptSparse installed.
    """
    key = str(name).strip().lower()
    if key == "ipopt":
        return IpoptDriver(**options)
    if key == "pyoptsparse-ipopt":
        try:
            import pyoptsparse  # noqa: F401
        except ImportError as err:
            raise ImportError(f"make_driver('pyoptsparse-ipopt'): {_PYOPTSPARSE_HINT}") from err
        opt_settings = options.pop("opt_settings", None)
        driver = om.pyOptSparseDriver(optimizer="IPOPT", **options)
        if opt_settings:
            driver.opt_settings.update(opt_settings)
        return driver
    if key == "slsqp":
        opt_settings = options.pop("opt_settings", None)
        driver = om.ScipyOptimizeDriver(optimizer="SLSQP", **options)
        if opt_settings:
            driver.opt_settings.update(opt_settings)
        return driver
    raise ValueError(f"Unknown driver name {name!r}; valid names: {', '.join(DRIVER_NAMES)}.")


__all__ = ["DRIVER_NAMES", "IPOPT_STATUS_NAMES", "IpoptDriver", "make_driver"]
