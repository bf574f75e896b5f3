"""One-line analytic-partials check for any launchtraj component.

Each test module that covers components lists ``PARTIALS_CASES`` (seeded, physically meaningful
inputs) and runs them with ``assert_partials``; ``test_partials_coverage.py`` fails when a
component class of the package appears in no module's ``PARTIALS_CASES``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import openmdao.api as om


@dataclass
class PartialsCase:
    """A component class, its options and the input values at which its partials are checked."""

    comp: type
    inputs: dict
    options: dict = field(default_factory=dict)
    label: str = ""

    @property
    def id(self) -> str:
        return f"{self.comp.__name__}{'-' + self.label if self.label else ''}"


def assert_partials(case: PartialsCase, rtol: float = 1e-8) -> dict:
    """Compare the analytic partials with complex step; fail on any mismatch or empty data.

    Each sub-jacobian must match to ``rtol`` relative to its largest complex-step entry (entries
    far below that scale are compared absolutely at ``rtol`` times the scale).
    """
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("comp", case.comp(**case.options), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name, val in case.inputs.items():
        prob.set_val(name, val)
    prob.run_model()
    data = prob.check_partials(method="cs", out_stream=None)
    sub = data.get("comp", {})
    assert sub, f"{case.id}: check_partials returned no data"
    checked = 0
    for (of, wrt), d in sub.items():
        ref = np.atleast_1d(d["J_fd"]).astype(float)
        # An undeclared pair has no analytic jacobian: it must be zero by complex step too.
        fwd = np.atleast_1d(d["J_fwd"]).astype(float) if "J_fwd" in d else np.zeros_like(ref)
        scale = max(np.max(np.abs(ref)), np.max(np.abs(fwd)), 1e-300)
        err = np.max(np.abs(fwd - ref))
        assert err <= rtol * scale or err < 1e-14, (
            f"{case.id}: d{of}/d{wrt} analytic vs complex step: max error {err:.3e} "
            f"at scale {scale:.3e}")
        checked += np.count_nonzero(ref)
    assert checked > 0, f"{case.id}: every checked partial is zero; the inputs are not seeded"
    return sub


def seeded(rng: np.random.Generator, low, high, shape):
    """Uniform random values in [low, high): reproducible, non-trivial inputs."""
    return rng.uniform(low, high, size=shape)


def worst_relative_error(data: dict) -> float:
    """Largest |analytic - reference| / max|reference| over the blocks of a ``check_totals``
    result, or of a ``check_partials`` result (one dict of blocks per component); blocks whose
    reference is zero everywhere are skipped. The analytic jacobian is ``J_fwd`` or, for a
    problem in reverse mode, ``J_rev``."""
    blocks = data.values()
    if blocks and all(isinstance(k, str) for k in data):  # check_partials: component -> blocks
        blocks = [d for comp in data.values() for d in comp.values()]
    worst = 0.0
    for d in blocks:
        ref = np.abs(d["J_fd"]).max()
        if ref > 0:
            analytic = d["J_fwd"] if "J_fwd" in d else d["J_rev"]
            worst = max(worst, float(np.abs(analytic - d["J_fd"]).max() / ref))
    return worst
