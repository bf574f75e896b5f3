"""The mass budget of a mission: lift-off mass, drops at separations and jettisons, propellant.

Dymos links two phase variables; a drop whose mass is a model input needs its own component
(docs/architecture.md). With m0_i, mf_i the mass at the start and end of ascent phase i (read
from the timeseries), the stage inputs dry_s and load_s, the payload and the fairing mass:

    gross_liftoff_mass    = payload + fairing + sum_s (dry_s + load_s)
    liftoff_mass_error    = m0_0 - gross_liftoff_mass                                   (= 0)
    used_s                = sum over the phases burning s of (m0_i - mf_i)
    drop_error_k          = m0_(k+1) - mf_k + sum_(s separating at k) (dry_s + load_s - used_s)
                            + fairing [if jettisoned at k]                              (= 0)
    propellant_margin_s   = load_s - used_s         (= 0 at burnout, >= 0 otherwise)
    total_propellant_mass = sum_s load_s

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
    ``drops`` ([(boundary index k, separating stages, fairing dropped)]), ``fairing`` (the
    vehicle has one). Inputs ``initial_mass:<phase>``, ``final_mass:<phase>`` [kg],
    ``<stage>:dry_mass``, ``<stage>:propellant_mass`` [kg], ``payload_mass`` [kg],
    ``fairing_mass`` [kg] (with a fairing).
    """

    def initialize(self):
        self.options.declare("phases", types=(list, tuple))
        self.options.declare("burns", types=dict)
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
        self.add_input("payload_mass", val=0.0, units="kg", desc="payload mass")
        if self._circularizes:
            self.add_input(stage_input(self._last_stage, "isp"), val=300.0, units="s",
                           desc="vacuum Isp of the stage that circularizes")
            self.add_output("circularization_propellant", val=0.0, units="kg",
                            desc="propellant of the impulsive circularization (rocket equation)")
        if o["fairing"]:
            self.add_input("fairing_mass", val=1.0e3, units="kg", desc="fairing mass")
        self.add_output("gross_liftoff_mass", val=1.0e5, units="kg",
                        desc="payload + fairing + every stage's dry mass and propellant load")
        self.add_output("liftoff_mass_error", val=0.0, units="kg",
                        desc="initial mass of the first phase - gross_liftoff_mass")
        self.add_output("total_propellant_mass", val=1.0e5, units="kg",
                        desc="sum of the propellant loads")
        self.add_output("delivered_payload_mass", val=0.0, units="kg",
                        desc="the payload mass input, as an output (maximum-payload objective)")
        for k, _, _ in o["drops"]:
            self.add_output(f"drop_error:{k}", val=0.0, units="kg",
                            desc=f"mass continuity with the drops after phase {k}")
        for s in o["burns"]:
            self.add_output(f"{s}:propellant_margin", val=0.0, units="kg",
                            desc=f"propellant load - propellant burned, stage {s}")
            self.add_output(f"{s}:propellant_used", val=0.0, units="kg",
                            desc=f"propellant burned by stage {s}")
        self._declare()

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

    def _declare(self):
        o = self.options
        dp = self.declare_partials
        phases = o["phases"]
        masses = [stage_input(s, q) for s in o["burns"] for q in ("dry_mass", "propellant_mass")]
        masses += ["payload_mass"] + (["fairing_mass"] if o["fairing"] else [])
        for name in masses:
            dp("gross_liftoff_mass", name, val=1.0)
            dp("liftoff_mass_error", name, val=-1.0)
        dp("liftoff_mass_error", f"initial_mass:{phases[0]}", val=1.0)
        dp("delivered_payload_mass", "payload_mass", val=1.0)
        for s, burned in o["burns"].items():
            dp("total_propellant_mass", stage_input(s, "propellant_mass"), val=1.0)
            dp(f"{s}:propellant_margin", stage_input(s, "propellant_mass"), val=1.0)
            for p in burned:
                for out, sign in ((f"{s}:propellant_margin", -1.0),
                                  (f"{s}:propellant_used", 1.0)):
                    dp(out, f"initial_mass:{p}", val=sign)
                    dp(out, f"final_mass:{p}", val=-sign)
        if self._circularizes:
            s, last = self._last_stage, f"final_mass:{phases[-1]}"
            isp = stage_input(s, "isp")
            for name in (last, isp):
                dp("circularization_propellant", name)
                dp(f"{s}:propellant_margin", name)
                dp(f"{s}:propellant_used", name)
        for k, stages, fairing in o["drops"]:
            out = f"drop_error:{k}"
            coef = {f"initial_mass:{phases[k + 1]}": 1.0, f"final_mass:{phases[k]}": -1.0}
            for s in stages:
                coef[stage_input(s, "dry_mass")] = 1.0
                coef[stage_input(s, "propellant_mass")] = 1.0
                for p in o["burns"][s]:  # - used_s
                    coef[f"initial_mass:{p}"] = coef.get(f"initial_mass:{p}", 0.0) - 1.0
                    coef[f"final_mass:{p}"] = coef.get(f"final_mass:{p}", 0.0) + 1.0
            if fairing:
                coef["fairing_mass"] = 1.0
            for name, val in coef.items():
                if val != 0.0:
                    dp(out, name, val=val)

    def compute(self, inputs, outputs):
        o = self.options
        phases = o["phases"]
        used = {s: sum(inputs[f"initial_mass:{p}"] - inputs[f"final_mass:{p}"] for p in burned)
                for s, burned in o["burns"].items()}
        load = {s: inputs[stage_input(s, "propellant_mass")] for s in o["burns"]}
        dry = {s: inputs[stage_input(s, "dry_mass")] for s in o["burns"]}
        fairing = inputs["fairing_mass"] if o["fairing"] else 0.0
        glow = inputs["payload_mass"] + fairing + sum(dry[s] + load[s] for s in o["burns"])
        outputs["gross_liftoff_mass"] = glow
        outputs["liftoff_mass_error"] = inputs[f"initial_mass:{phases[0]}"] - glow
        outputs["total_propellant_mass"] = sum(load.values())
        outputs["delivered_payload_mass"] = inputs["payload_mass"]
        if self._circularizes:
            burn = self._burn(inputs)[0]
            outputs["circularization_propellant"] = burn
            used[self._last_stage] = used[self._last_stage] + burn
        for s in o["burns"]:
            outputs[f"{s}:propellant_margin"] = load[s] - used[s]
            outputs[f"{s}:propellant_used"] = used[s]
        for k, stages, dropped_fairing in o["drops"]:
            err = inputs[f"initial_mass:{phases[k + 1]}"] - inputs[f"final_mass:{phases[k]}"]
            err = err + sum(dry[s] + load[s] - used[s] for s in stages)
            outputs[f"drop_error:{k}"] = err + (fairing if dropped_fairing else 0.0)

    def compute_partials(self, inputs, partials):
        if not self._circularizes:
            return
        s, last = self._last_stage, self.options["phases"][-1]
        mf, isp = f"final_mass:{last}", stage_input(s, "isp")
        _, d_mf, d_isp = self._burn(inputs)
        # used_s = sum over its phases of (m0 - mf) + burn: -1 from the last phase if it burns s
        linear = -1.0 if last in self.options["burns"][s] else 0.0
        partials["circularization_propellant", mf] = d_mf
        partials["circularization_propellant", isp] = d_isp
        partials[f"{s}:propellant_used", mf] = linear + d_mf
        partials[f"{s}:propellant_used", isp] = d_isp
        partials[f"{s}:propellant_margin", mf] = -(linear + d_mf)
        partials[f"{s}:propellant_margin", isp] = -d_isp
