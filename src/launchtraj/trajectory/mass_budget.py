"""The mass budget of a mission: lift-off mass, drops at separations and jettisons, propellant.

Dymos links two phase variables; a drop whose mass is a model input needs its own component
(docs/architecture.md). With m0_i, mf_i the mass at the start and end of ascent phase i (read
from the timeseries), the stage inputs dry_s and load_s, the payload and the fairing mass:

    gross_liftoff_mass    = payload + fairing + sum_s (dry_s + load_s) + sum_g N_g (dry_g + load_g)
    liftoff_mass_error    = m0_0 - gross_liftoff_mass                                   (= 0)
    used_s                = sum over the phases burning s of (m0_i - mf_i)
                            - sum_(g burning beside s) N_g load_g
    drop_error_k          = m0_(k+1) - mf_k + sum_(s separating at k) (dry_s + load_s - used_s)
                            + sum_(g burned out at k) N_g dry_g
                            + fairing [if jettisoned at k]                              (= 0)
    propellant_margin_s   = load_s - used_s         (= 0 at burnout, >= 0 otherwise)
    total_propellant_mass = sum_s load_s + sum_g N_g load_g
    final_mass            = mf_last (less the circularization propellant below)

for the stages s and the booster groups g of N_g boosters (per-booster inputs dry_g, load_g).
A booster group burns at full thrust and is dropped at its burnout (``trajectory.group`` holds
its phases to its burn time), so its whole load is burned in the phases it burns through: the
core's share of their mass change is the rest.

With an impulsive circularization of delta-v dv after the ascent (``circularization_delta_v``)
the last stage also burns, by the rocket equation at its vacuum Isp,

    circularization_propellant = mf_last (1 - exp(-dv / (G0 isp_last)))

which counts in that stage's used propellant.

A stage that separates with propellant left drops it with its dry mass. Every relation but
the circularization is linear: constant partials declared with ``val``.
"""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from launchtraj.constants import G0


def stage_input(stage: str, quantity: str) -> str:
    """Promoted name of a stage's vehicle quantity (``first:dry_mass``)."""
    return f"{stage}:{quantity}"


class MassBudgetComp(om.ExplicitComponent):
    """Mass budget of a mission (module docstring).

    Options: ``phases`` (ascent phase names in order), ``burns`` ({stage: [phase names]}),
    ``boosters`` ({group: (booster count, the stage it burns beside)}), ``drops`` ([(boundary
    index k, separating stages, fairing dropped, burned-out groups)]), ``fairing`` (the vehicle
    has one). Inputs ``initial_mass:<phase>``, ``final_mass:<phase>`` [kg],
    ``<stage or group>:dry_mass``, ``<stage or group>:propellant_mass`` [kg] (a group's per
    booster), ``payload_mass`` [kg], ``fairing_mass`` [kg] (with a fairing).
    """

    def initialize(self):
        self.options.declare("phases", types=(list, tuple))
        self.options.declare("burns", types=dict)
        self.options.declare("boosters", types=dict, default={})
        self.options.declare("drops", types=(list, tuple), default=())
        self.options.declare("fairing", types=bool, default=False)
        self.options.declare("circularization_delta_v", types=float, default=0.0,
                             desc="impulsive circularization after the ascent [m/s] (0: none)")
        self.options.declare("circularization_stage", types=str, default="",
                             desc="the stage that circularizes (the last to burn)")

    def setup(self):
        o = self.options
        for p in o["phases"]:
            self.add_input(f"initial_mass:{p}", val=1.0e5, units="kg",
                           desc=f"mass at the start of phase {p}")
            self.add_input(f"final_mass:{p}", val=1.0e5, units="kg",
                           desc=f"mass at the end of phase {p}")
        for s in o["burns"]:
            self.add_input(stage_input(s, "dry_mass"), val=1.0e4, units="kg",
                           desc=f"dry mass of stage {s}")
            self.add_input(stage_input(s, "propellant_mass"), val=1.0e5, units="kg",
                           desc=f"propellant load of stage {s}")
        for g in o["boosters"]:
            self.add_input(stage_input(g, "dry_mass"), val=1.0e3, units="kg",
                           desc=f"dry mass of one booster of group {g}")
            self.add_input(stage_input(g, "propellant_mass"), val=1.0e4, units="kg",
                           desc=f"propellant load of one booster of group {g}")
        self.add_input("payload_mass", val=0.0, units="kg", desc="payload mass")
        if self._circularizes:
            self.add_input(stage_input(self._last_stage, "isp"), val=300.0, units="s",
                           desc="vacuum Isp of the stage that circularizes")
            self.add_output("circularization_propellant", val=0.0, units="kg",
                            desc="propellant of the impulsive circularization (rocket equation)")
        if o["fairing"]:
            self.add_input("fairing_mass", val=1.0e3, units="kg", desc="fairing mass")
        self.add_output("gross_liftoff_mass", val=1.0e5, units="kg",
                        desc="payload + fairing + every stage's and booster's dry mass and "
                             "propellant load")
        self.add_output("liftoff_mass_error", val=0.0, units="kg",
                        desc="initial mass of the first phase - gross_liftoff_mass")
        self.add_output("total_propellant_mass", val=1.0e5, units="kg",
                        desc="sum of the propellant loads")
        self.add_output("delivered_payload_mass", val=0.0, units="kg",
                        desc="the payload mass input, as an output (maximum-payload objective)")
        self.add_output("final_mass", val=1.0e4, units="kg",
                        desc="mass on the target orbit (after any circularization)")
        for k, *_ in o["drops"]:
            self.add_output(f"drop_error:{k}", val=0.0, units="kg",
                            desc=f"mass continuity with the drops after phase {k}")
        for s in o["burns"]:
            self.add_output(f"{s}:propellant_margin", val=0.0, units="kg",
                            desc=f"propellant load - propellant burned, stage {s}")
            self.add_output(f"{s}:propellant_used", val=0.0, units="kg",
                            desc=f"propellant burned by stage {s}")
        self._coefs = self._linear()
        for out, coefs in self._coefs.items():
            for name, val in coefs.items():
                if val != 0.0:
                    self.declare_partials(out, name, val=val)
        if self._circularizes:
            s, last = self._last_stage, f"final_mass:{o['phases'][-1]}"
            for name in (last, stage_input(s, "isp")):
                for out in ("circularization_propellant", "final_mass",
                            f"{s}:propellant_margin", f"{s}:propellant_used"):
                    self.declare_partials(out, name)

    @property
    def _circularizes(self) -> bool:
        return self.options["circularization_delta_v"] > 0.0

    @property
    def _last_stage(self) -> str:
        return self.options["circularization_stage"]

    def _burn(self, inputs):
        """(propellant, d/d final mass, d/d isp) of the impulsive circularization."""
        dv = self.options["circularization_delta_v"]
        mf = inputs[f"final_mass:{self.options['phases'][-1]}"]
        isp = inputs[stage_input(self._last_stage, "isp")]
        e = np.exp(-dv / (G0 * isp))
        return mf * (1.0 - e), 1.0 - e, -mf * e * dv / (G0 * isp ** 2)

    def _used(self, s) -> dict:
        """used_s as {input: coefficient} (module docstring)."""
        o = self.options
        c = {}
        for p in o["burns"][s]:
            c[f"initial_mass:{p}"] = c.get(f"initial_mass:{p}", 0.0) + 1.0
            c[f"final_mass:{p}"] = c.get(f"final_mass:{p}", 0.0) - 1.0
        for g, (count, stage) in o["boosters"].items():
            if stage == s:
                c[stage_input(g, "propellant_mass")] = -float(count)
        return c

    def _linear(self) -> dict:
        """Every linear relation of the module docstring as {output: {input: coefficient}}:
        the constant partials (the circularization's rocket-equation terms are added apart;
        the tests check ``compute`` against them)."""
        o = self.options
        phases = o["phases"]
        glow = {"payload_mass": 1.0, **({"fairing_mass": 1.0} if o["fairing"] else {})}
        total = {}
        for s in o["burns"]:
            for q in ("dry_mass", "propellant_mass"):
                glow[stage_input(s, q)] = 1.0
            total[stage_input(s, "propellant_mass")] = 1.0
        for g, (count, _) in o["boosters"].items():
            for q in ("dry_mass", "propellant_mass"):
                glow[stage_input(g, q)] = float(count)
            total[stage_input(g, "propellant_mass")] = float(count)
        out = {"gross_liftoff_mass": glow, "total_propellant_mass": total,
               "liftoff_mass_error": {f"initial_mass:{phases[0]}": 1.0,
                                      **{k: -v for k, v in glow.items()}},
               "delivered_payload_mass": {"payload_mass": 1.0},
               "final_mass": {f"final_mass:{phases[-1]}": 1.0}}
        for s in o["burns"]:
            used = self._used(s)
            out[f"{s}:propellant_used"] = used
            out[f"{s}:propellant_margin"] = {stage_input(s, "propellant_mass"): 1.0,
                                             **{k: -v for k, v in used.items()}}
        for k, stages, fairing, groups in o["drops"]:
            c = {f"initial_mass:{phases[k + 1]}": 1.0, f"final_mass:{phases[k]}": -1.0}
            for s in stages:  # + dry_s + load_s - used_s
                for name, val in [(stage_input(s, "dry_mass"), 1.0),
                                  (stage_input(s, "propellant_mass"), 1.0),
                                  *((n, -v) for n, v in self._used(s).items())]:
                    c[name] = c.get(name, 0.0) + val
            for g in groups:
                c[stage_input(g, "dry_mass")] = float(o["boosters"][g][0])
            if fairing:
                c["fairing_mass"] = 1.0
            out[f"drop_error:{k}"] = c
        return out

    def compute(self, inputs, outputs):
        # the relations of ``_linear`` written out, in the order of the formulas: IPOPT's path
        # on the longer missions (the 2D transfer example, 283 iterations) is sensitive to the
        # last bit of these sums
        o = self.options
        phases = o["phases"]
        count = {g: float(n) for g, (n, _) in o["boosters"].items()}
        used = {s: sum(inputs[f"initial_mass:{p}"] - inputs[f"final_mass:{p}"] for p in burned)
                for s, burned in o["burns"].items()}
        for g, (_, s) in o["boosters"].items():
            used[s] = used[s] - count[g] * inputs[stage_input(g, "propellant_mass")]
        load = {s: inputs[stage_input(s, "propellant_mass")] for s in o["burns"]}
        dry = {s: inputs[stage_input(s, "dry_mass")] for s in o["burns"]}
        boost = {g: count[g] * inputs[stage_input(g, "dry_mass")] for g in count}
        fairing = inputs["fairing_mass"] if o["fairing"] else 0.0
        glow = inputs["payload_mass"] + fairing + sum(dry[s] + load[s] for s in o["burns"])
        glow = glow + sum(boost[g] + count[g] * inputs[stage_input(g, "propellant_mass")]
                          for g in count)
        outputs["gross_liftoff_mass"] = glow
        outputs["liftoff_mass_error"] = inputs[f"initial_mass:{phases[0]}"] - glow
        outputs["total_propellant_mass"] = sum(load.values()) + sum(
            count[g] * inputs[stage_input(g, "propellant_mass")] for g in count)
        outputs["delivered_payload_mass"] = inputs["payload_mass"]
        outputs["final_mass"] = inputs[f"final_mass:{phases[-1]}"]
        if self._circularizes:
            burn = self._burn(inputs)[0]
            outputs["circularization_propellant"] = burn
            outputs["final_mass"] -= burn
            used[self._last_stage] = used[self._last_stage] + burn
        for s in o["burns"]:
            outputs[f"{s}:propellant_margin"] = load[s] - used[s]
            outputs[f"{s}:propellant_used"] = used[s]
        for k, stages, dropped_fairing, groups in o["drops"]:
            err = inputs[f"initial_mass:{phases[k + 1]}"] - inputs[f"final_mass:{phases[k]}"]
            err = err + sum(dry[s] + load[s] - used[s] for s in stages)
            err = err + sum(boost[g] for g in groups)
            outputs[f"drop_error:{k}"] = err + (fairing if dropped_fairing else 0.0)

    def compute_partials(self, inputs, partials):
        if not self._circularizes:
            return
        s, last = self._last_stage, self.options["phases"][-1]
        mf, isp = f"final_mass:{last}", stage_input(s, "isp")
        _, d_mf, d_isp = self._burn(inputs)
        # the linear part's coefficient on the last final mass, plus the burn's
        used = self._coefs[f"{s}:propellant_used"].get(mf, 0.0)
        partials["circularization_propellant", mf] = d_mf
        partials["circularization_propellant", isp] = d_isp
        partials["final_mass", mf] = 1.0 - d_mf
        partials["final_mass", isp] = -d_isp
        partials[f"{s}:propellant_used", mf] = used + d_mf
        partials[f"{s}:propellant_used", isp] = d_isp
        partials[f"{s}:propellant_margin", mf] = -(used + d_mf)
        partials[f"{s}:propellant_margin", isp] = -d_isp
