"""Dymos phase builders: one per guidance law of the seed (section 6.1), and a free-control
2D phase (pitch, optionally throttle, as dynamic controls; seed section 9)."""

from launchtraj.phases.builders import (
                                        PHASE_BUILDERS,
                                        bilinear_tangent_phase,
                                        exponential_decay_phase,
                                        gravity_turn_phase,
                                        linear_pitch_over_phase,
                                        vertical_liftoff_phase,
)
from launchtraj.phases.common import (
                                        STATE_UNITS,
                                        STATES_2D,
                                        STATES_VERTICAL,
                                        PhaseEstimate,
                                        make_transcription,
                                        set_phase_guess,
                                        state_scaling,
)
from launchtraj.phases.free_control import PITCH_BOUNDS, free_control_phase

__all__ = [
                                        "PHASE_BUILDERS",
                                        "PITCH_BOUNDS",
                                        "STATES_2D",
                                        "STATES_VERTICAL",
                                        "STATE_UNITS",
                                        "PhaseEstimate",
                                        "bilinear_tangent_phase",
                                        "exponential_decay_phase",
                                        "free_control_phase",
                                        "gravity_turn_phase",
                                        "linear_pitch_over_phase",
                                        "make_transcription",
                                        "set_phase_guess",
                                        "state_scaling",
                                        "vertical_liftoff_phase",
]
