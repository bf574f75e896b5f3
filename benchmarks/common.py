"""Set-up shared by the benchmark scripts (run from this folder or as ``python benchmarks/...``).

Importing it gives OpenMDAO a temporary work directory: every Problem (simulate's too) makes a
``<problem>_out`` folder there rather than in the checkout.
"""

import contextlib
import io
import os
import tempfile
import warnings

os.environ.setdefault("OPENMDAO_WORKDIR", tempfile.mkdtemp(prefix="launchtraj_bench_"))

REPEAT_LIMIT = 20.0
"""A configuration whose first run takes at least this long [s] is not repeated."""


def load_average() -> str:
    """The 1/5/15-minute load averages, printed with every benchmark (shared machines)."""
    return "load average " + " / ".join(f"{x:.2f}" for x in os.getloadavg())


def quiet():
    """Silence OpenMDAO's/Dymos' prints (coloring report, simulate banners) and warnings."""
    stack = contextlib.ExitStack()
    stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
    stack.enter_context(warnings.catch_warnings())
    warnings.simplefilter("ignore")
    return stack
