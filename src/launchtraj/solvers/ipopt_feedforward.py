"""The IPOPT driver's feed-forward total derivatives (``IpoptDriver``'s mixin): set-up with
the column coloring, the jacobian values at a point, the structure handed to IPOPT and the
check for rows or columns that are zero (``solvers.feedforward_totals``)."""

from __future__ import annotations

import time

import numpy as np
from openmdao.core.driver import DriverResult
from openmdao.utils.om_warnings import DerivativesWarning, issue_warning

from launchtraj.solvers.column_coloring import color_columns
from launchtraj.solvers.feedforward_totals import FeedForwardTotals, NotFeedForward, ineligibility


class FeedForwardMixin:
    """Methods of ``IpoptDriver`` for the derivatives from the declared partials."""

    def _setup_feedforward(self, prob, obj_name):
        """FeedForwardTotals with its column coloring, or None (``totals_reason`` says why)."""
        self.totals_method = "openmdao"
        self.totals_reason = ""
        self.num_colors = 0
        if self.options["totals"] == "openmdao":
            self.totals_reason = "option totals='openmdao'"
            return None
        reason = ineligibility(prob)
        if reason is None and self.recording_options["record_derivatives"]:
            reason = "record_derivatives is on (recorded through OpenMDAO's totals)"
        if reason is None and "totals" in self.options["debug_print"]:
            reason = "debug_print 'totals' is on (printed by OpenMDAO's totals)"
        ff = None
        if reason is None:
            try:
                self._ff_of = [obj_name] + self._nl_cons + self._lin_cons  # rows of its jacobian
                ff = FeedForwardTotals(prob, self, self._ff_of, self._dv_names)
            except NotFeedForward as err:
                reason = str(err)
        if reason is not None:
            self.totals_reason = reason
            return None
        t0 = time.perf_counter()
        self._ff_sparsity = ff.sparsity()
        t1 = time.perf_counter()
        ff.set_colors(color_columns(self._ff_sparsity))
        self.num_colors = ff.num_colors
        self.sparsity_time = t1 - t0
        self.coloring_time = time.perf_counter() - t1
        self.totals_method = "feedforward"
        if self._coloring_info.dynamic and self._coloring_info.show_summary:
            print(f"{self.msginfo}: total jacobian {ff.shape[0]} x {ff.shape[1]}, "
                  f"{self._ff_sparsity.nnz} nonzeros, {ff.num_colors} colors (feed-forward "
                  f"partials; sparsity {self.sparsity_time:.3f} s, coloring "
                  f"{self.coloring_time:.3f} s)")
        return ff

    @DriverResult.track_stats(kind="deriv")
    def _feedforward_totals(self):
        """Partials at the model's current point, then the total-jacobian values (IPOPT order)."""
        self._ff.linearize()
        return self._ff.values(self._ff_rows, self._ff_cols)

    def _check_feedforward_jac(self, vals):
        """Zero rows/columns of the first jacobian, reported as OpenMDAO's check does."""
        tol = self.options["singular_jac_tol"]
        nz = np.abs(vals) > tol
        rows = np.zeros(self._ff.shape[0], dtype=bool)
        cols = np.zeros(self._ff.shape[1], dtype=bool)
        rows[self._ff_rows[nz]] = True
        cols[self._ff_cols[nz]] = True
        of = self._ff_of
        msgs = []
        if not rows.all():
            sizes = [self._responses[c]["size"] for c in of]
            msgs.append("The following constraints or objectives cannot be impacted by the "
                        "design variables of the problem at the current design point: "
                        + ", ".join(_names_at(np.nonzero(~rows)[0], of, sizes)))
        if not cols.all():
            sizes = [self._designvars[d]["size"] for d in self._dv_names]
            msgs.append("The following design variables have no impact on the constraints or "
                        "objective at the current design point: "
                        + ", ".join(_names_at(np.nonzero(~cols)[0], self._dv_names, sizes)))
        if msgs:
            if self.options["singular_jac_behavior"] == "error":
                raise RuntimeError("\n".join(msgs))
            issue_warning("\n".join(msgs), category=DerivativesWarning)

    def _feedforward_structure(self):
        """IPOPT's constraint-jacobian structure from the feed-forward sparsity.

        Row 0 of that sparsity is the objective (its entries are the gradient's nonzeros), rows
        1... are g's rows, nonlinear then linear constraints.
        """
        sp = self._ff_sparsity
        order = np.lexsort((sp.col, sp.row))
        rows, cols = sp.row[order].astype(int), sp.col[order].astype(int)
        obj = rows == 0
        self._ff_rows = np.concatenate([rows[obj], rows[~obj]])
        self._ff_cols = np.concatenate([cols[obj], cols[~obj]])
        self._ff_nobj = int(obj.sum())
        self.jac_sparsity_source = "feedforward"
        return rows[~obj] - 1, cols[~obj]


def _names_at(index, names, sizes):
    """``name[i]`` labels of flat positions ``index`` in a vector of the named blocks."""
    ends = np.cumsum(sizes)
    which = np.searchsorted(ends, index, side="right")
    return [f"{names[w]}[{i - (ends[w] - sizes[w])}]" for w, i in zip(which, index)]
