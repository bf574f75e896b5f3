"""IPOPT's options and return codes: the library's defaults, how a value is passed, and the
check of a mission file's ``[solver.ipopt]`` table against IPOPT itself."""

from __future__ import annotations

import numpy as np

try:
    import cyipopt
except ImportError:  # pragma: no cover - cyipopt-wheels is a hard dependency
    cyipopt = None

#: IPOPT ApplicationReturnStatus values (IpReturnCodes_inc.h, IPOPT 3.14).
IPOPT_STATUS_NAMES = {
    0: "Solve_Succeeded",
    1: "Solved_To_Acceptable_Level",
    2: "Infeasible_Problem_Detected",
    3: "Search_Direction_Becomes_Too_Small",
    4: "Diverging_Iterates",
    5: "User_Requested_Stop",
    6: "Feasible_Point_Found",
    -1: "Maximum_Iterations_Exceeded",
    -2: "Restoration_Failed",
    -3: "Error_In_Step_Computation",
    -4: "Maximum_CpuTime_Exceeded",
    -5: "Maximum_WallTime_Exceeded",
    -10: "Not_Enough_Degrees_Of_Freedom",
    -11: "Invalid_Problem_Definition",
    -12: "Invalid_Option",
    -13: "Invalid_Number_Detected",
    -100: "Unrecoverable_Exception",
    -101: "NonIpopt_Exception_Thrown",
    -102: "Insufficient_Memory",
    -199: "Internal_Error",
}

#: Options given to IPOPT unless overridden in ``options['ipopt_options']``.
DEFAULT_IPOPT_OPTIONS = {
    # OpenMDAO provides no second derivatives.
    "hessian_approximation": "limited-memory",
    "linear_solver": "mumps",
    # The low-rank quasi-Newton term as extra rows of the augmented system, factored with it,
    # instead of Sherman-Morrison (2 x history extra back-solves per iteration): same
    # 20 iterations on P1 at 400 nodes, IPOPT's own time 0.12-0.13 s instead of 0.32-0.33 s.
    "limited_memory_aug_solver": "extended",
    # Suppress the IPOPT banner.
    "sb": "yes",
}


def ipopt_value(val):
    """An option value as IPOPT takes it: 'yes'/'no' for booleans, plain int/float."""
    if isinstance(val, (bool, np.bool_)):
        return "yes" if val else "no"
    if isinstance(val, np.integer):
        return int(val)
    if isinstance(val, np.floating):
        return float(val)
    return val


class _OptionProbe:
    """The smallest NLP cyipopt accepts: only used to ask IPOPT whether options are valid."""

    def objective(self, x):
        return 0.0

    def gradient(self, x):
        return np.zeros(1)


def rejected_ipopt_options(options: dict) -> dict:
    """Options IPOPT itself rejects (unknown name, wrong type), as {name: value}.

    Asked of IPOPT before a solve, so a mission file's ``[solver.ipopt]`` is checked on load
    rather than after the problem is built (IPOPT prints its own explanation of each).
    """
    nlp = cyipopt.Problem(n=1, m=0, problem_obj=_OptionProbe(), lb=[0.0], ub=[1.0])
    rejected = {}
    for key, val in options.items():
        try:
            nlp.add_option(key, ipopt_value(val))
        except TypeError:
            rejected[key] = val
    return rejected


def add_ipopt_options(nlp, driver_options, msginfo: str) -> None:
    """Give ``nlp`` the library's IPOPT options, the driver's print level, iteration limit and
    tolerance, then ``ipopt_options`` over them; an option IPOPT rejects is a ValueError."""
    opts = dict(DEFAULT_IPOPT_OPTIONS)
    opts["print_level"] = driver_options["print_level"]
    opts["max_iter"] = driver_options["max_iter"]
    opts["tol"] = float(driver_options["tol"])
    opts.update(driver_options["ipopt_options"])
    for key, val in opts.items():
        val = ipopt_value(val)
        try:
            nlp.add_option(key, val)
        except TypeError as err:
            raise ValueError(f"{msginfo}: IPOPT rejected option {key}={val!r} ({err}).") from err
