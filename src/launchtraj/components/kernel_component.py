"""The one wrapper between a physics kernel and OpenMDAO.

Every component of the library is a ``KernelComponent``: it lists its variables once (name,
units, description, per-node shape, static or not, Dymos state-rate tag) and delegates all
arithmetic to a kernel of ``launchtraj.physics``. The same kernel is called by the single
shooting propagator, so each equation exists exactly once.

Kernel contract
---------------
``kernel(inputs, derivs) -> (outputs, partials)`` where ``inputs`` maps input names to arrays of
shape ``(num_nodes, *shape)`` (static inputs arrive with shape ``(1, *shape)`` and broadcast),
``outputs`` maps output names to arrays of shape ``(num_nodes, *shape)`` and, when ``derivs`` is
true, ``partials`` maps ``(output, input)`` to arrays of shape
``(num_nodes, *out_shape, *in_shape)`` (anything that broadcasts to it). Pairs not returned are
structurally zero. The kernel must return the same set of pairs for any input value.

Sparsity declared from that contract: a per-node input gives a block-diagonal sub-jacobian (one
``out_size x in_size`` block per node); a static input gives one column block per node, tagged
``dymos.static_target`` so Dymos connects a single parameter value to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import openmdao.api as om

from launchtraj.variables import SHARED_INPUT_DEFAULTS, STATIC_INPUTS


@dataclass(frozen=True)
class Var:
    """Declaration of one component variable.

    Parameters
    ----------
    name : str
        Variable name, spelled out (``dynamic_pressure``, not ``q``).
    units : str or None
        OpenMDAO units string.
    desc : str
        One-line description.
    val : float or array_like
        Default value, scalar or of the per-node shape. Inputs named in
        ``launchtraj.variables.SHARED_INPUT_DEFAULTS`` take the shared default instead, so that
        components promoted together agree; the default actually used is also the point at
        which the kernel's partials structure is probed at setup (keep it physical).
    shape : tuple
        Per-node shape, ``()`` for a scalar per node.
    static : bool
        Inputs only: one value for all nodes (a design parameter), tagged for Dymos.
    rate_of : str or None
        Outputs only: the Dymos state this output is the rate of.
    """

    name: str
    units: str | None
    desc: str
    val: float | tuple = 1.0
    shape: tuple = ()
    static: bool = False
    rate_of: str | None = None

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=int))


class KernelComponent(om.ExplicitComponent):
    """Vectorized explicit component whose values and partials come from one kernel.

    Subclasses set ``inputs`` and ``outputs`` (tuples of ``Var``) and implement ``kernel``.
    Options beyond ``num_nodes`` are declared in ``declare_options`` and read by the kernel
    through ``self.options``.
    """

    inputs: tuple[Var, ...] = ()
    outputs: tuple[Var, ...] = ()

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, lower=1,
                             desc="number of nodes at which the relation is evaluated")
        self.declare_options()

    def declare_options(self):
        """Declare component-specific options (override)."""

    def rate_tag(self, var: Var) -> str | None:
        """The state whose rate ``var`` is declared to Dymos as (override to hide one)."""
        return var.rate_of

    def kernel(self, inputs: dict, derivs: bool):  # pragma: no cover - abstract
        raise NotImplementedError

    # ------------------------------------------------------------------ OpenMDAO API
    def setup(self):
        nn = self.options["num_nodes"]
        for var in self.inputs:
            rows = 1 if var.static else nn
            tags = ["dymos.static_target"] if var.static else []
            self.add_input(var.name, val=np.broadcast_to(self._default(var), (rows, *var.shape)),
                           units=var.units, desc=var.desc, tags=tags)
        for var in self.outputs:
            state = self.rate_tag(var)
            tags = [f"dymos.state_rate_source:{state}"] if state else []
            self.add_output(var.name, val=np.broadcast_to(var.val, (nn, *var.shape)),
                            units=var.units, desc=var.desc, tags=tags)

    def setup_partials(self):
        nn = self.options["num_nodes"]
        ins = {v.name: v for v in self.inputs}
        outs = {v.name: v for v in self.outputs}
        for of, wrt in self._partial_pairs():
            o, i = outs[of], ins[wrt]
            # Per node: out_size x in_size block, out index major (C order of the kernel array).
            r_blk, c_blk = np.divmod(np.arange(o.size * i.size), i.size)
            node = np.arange(nn)[:, None]
            rows = (node * o.size + r_blk).ravel()
            cols = np.broadcast_to(c_blk + (0 if i.static else node * i.size),
                                   (nn, o.size * i.size)).ravel()
            self.declare_partials(of, wrt, rows=rows, cols=cols)

    def compute(self, inputs, outputs):
        values, _ = self.kernel(self._gather(inputs), derivs=False)
        nn = self.options["num_nodes"]
        for var in self.outputs:
            outputs[var.name] = np.broadcast_to(values[var.name], (nn, *var.shape))

    def compute_partials(self, inputs, partials):
        _, jac = self.kernel(self._gather(inputs), derivs=True)
        nn = self.options["num_nodes"]
        ins = {v.name: v for v in self.inputs}
        outs = {v.name: v for v in self.outputs}
        for (of, wrt), d in jac.items():
            shape = (nn, *outs[of].shape, *ins[wrt].shape)
            d = np.asarray(d)
            # Broadcasting aligns from the right: a partial of lower rank than its full shape
            # (e.g. (nn,) for a (3,) input) would be spread along the wrong axis, so only a
            # scalar or an array of the full rank is accepted.
            if d.ndim not in (0, len(shape)):
                raise ValueError(f"{type(self).__name__}: kernel partial ({of!r}, {wrt!r}) has "
                                 f"shape {d.shape}; expected a scalar or rank {len(shape)} "
                                 f"broadcastable to {shape}")
            partials[of, wrt] = np.broadcast_to(d, shape).ravel()

    # ------------------------------------------------------------------ helpers
    def _gather(self, inputs) -> dict:
        return {var.name: inputs[var.name] for var in self.inputs}

    def _default(self, var: Var):
        """The shared default of a promoted-by-name input, else the component's own."""
        if var.name not in SHARED_INPUT_DEFAULTS or var.static != (var.name in STATIC_INPUTS):
            return var.val
        units, val = SHARED_INPUT_DEFAULTS[var.name]
        if units != var.units:
            raise ValueError(f"{type(self).__name__}: input {var.name!r} declared in "
                             f"{var.units!r}, but the library spells it in {units!r} "
                             "(launchtraj.variables)")
        return val

    def _partial_pairs(self):
        """The (output, input) pairs the kernel returns, probed once at the default inputs."""
        probe = {v.name: np.broadcast_to(np.asarray(self._default(v), dtype=float),
                                         (1, *v.shape)).copy()
                 for v in self.inputs}
        with np.errstate(all="ignore"):
            _, jac = self.kernel(probe, derivs=True)
        names_in = {v.name for v in self.inputs}
        names_out = {v.name for v in self.outputs}
        for of, wrt in jac:
            if of not in names_out or wrt not in names_in:
                raise KeyError(f"{type(self).__name__}: kernel partial ({of!r}, {wrt!r}) names "
                               "a variable the component does not declare")
        return list(jac)
