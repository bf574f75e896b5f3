"""Scalar flight figures of a trajectory, with analytic partials: the final state and a
smooth maximum of the dynamic pressure over every node of every phase."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

KS_RHO = 50.0
"""KS aggregation parameter on q / KS_Q_REF."""
KS_Q_REF = 1.0e4
"""Dynamic-pressure reference [Pa] of the KS aggregate."""


def timeseries_length(traj, phase_name: str) -> int:
    """Rows of a phase's timeseries: the nodes of its transcription grid (known before setup)."""
    transcription = traj._phases[phase_name].options["transcription"]
    if transcription.grid_data is None:  # Dymos builds the grid in the transcription's __init__
        transcription.init_grid()
    return int(transcription.grid_data.num_nodes)


class FlightFiguresComp(om.ExplicitComponent):
    """final_altitude = radius_end - planet radius, final_speed, final_flight_path_angle,
    and max_dynamic_pressure = KS over all nodes' q:
    q_ref (m + ln(sum exp(rho (x - m))) / rho), x = q / q_ref, m = max(x) (the shift keeps exp
    finite and cancels in value and derivative; taken on the real part, so complex step works).
    The KS value bounds the nodal maximum from above by at most ln(N) / rho * q_ref.

    Inputs: radius_end [m], speed_end [m/s], flight_path_angle_end [rad] (the last
    phase's end), ``q:<phase>`` [Pa] (every node of each phase, shape from the connection).
    """

    def initialize(self):
        self.options.declare("planet_radius", types=float, desc="planet radius [m]")
        self.options.declare("phases", types=(list, tuple), desc="phase names")
        self.options.declare("ks_rho", types=float, default=KS_RHO)
        self.options.declare("q_ref", types=float, default=KS_Q_REF)

    def setup(self):
        self.add_input("radius_end", val=6.58e6, units="m", desc="radius at the end")
        self.add_input("speed_end", val=7.7e3, units="m/s", desc="speed at the end")
        self.add_input("flight_path_angle_end", val=0.0, units="rad",
                       desc="flight-path angle at the end")
        for p in self.options["phases"]:
            self.add_input(f"q:{p}", shape_by_conn=True, units="Pa",
                           desc=f"dynamic pressure at every node of phase {p}")
        self.add_output("final_altitude", val=2.0e5, units="m", desc="final altitude")
        self.add_output("final_speed", val=7.7e3, units="m/s",
                        desc="final speed relative to the planet")
        self.add_output("final_flight_path_angle", val=0.0, units="rad",
                        desc="final flight-path angle")
        self.add_output("max_dynamic_pressure", val=3.0e4, units="Pa",
                        desc="KS aggregate of the dynamic pressure over all nodes")

    def setup_partials(self):
        self.declare_partials("final_altitude", "radius_end", val=1.0)
        self.declare_partials("final_speed", "speed_end", val=1.0)
        self.declare_partials("final_flight_path_angle", "flight_path_angle_end", val=1.0)
        for p in self.options["phases"]:
            self.declare_partials("max_dynamic_pressure", f"q:{p}")

    def _ks(self, inputs):
        rho, q_ref = self.options["ks_rho"], self.options["q_ref"]
        x = np.concatenate([np.ravel(inputs[f"q:{p}"]) for p in self.options["phases"]])
        x = x / q_ref
        shift = np.max(x.real)
        w = np.exp(rho * (x - shift))
        total = np.sum(w)
        return q_ref * (shift + np.log(total) / rho), w / total

    def compute(self, inputs, outputs):
        outputs["final_altitude"] = inputs["radius_end"] - self.options["planet_radius"]
        outputs["final_speed"] = inputs["speed_end"]
        outputs["final_flight_path_angle"] = inputs["flight_path_angle_end"]
        outputs["max_dynamic_pressure"] = self._ks(inputs)[0]

    def compute_partials(self, inputs, partials):
        _, weights = self._ks(inputs)
        start = 0
        for p in self.options["phases"]:
            n = np.size(inputs[f"q:{p}"])
            partials["max_dynamic_pressure", f"q:{p}"] = weights[start:start + n][None, :]
            start += n
