"""Small helpers of the tests that build missions: revised copies of a preset, quiet solves.

``Mission`` is frozen; ``revised`` re-validates its fields as given (``exclude_unset``: the
phase options that apply to one kind only stay unset on the others) with some replaced, so a
revised mission goes through every check a new one does.
"""

from __future__ import annotations

import warnings

from launchtraj.mission import Mission


def revised(mission: Mission, phases: dict | None = None, stages: dict | None = None,
            **top) -> Mission:
    """``mission`` with fields replaced: ``phases`` {phase name: {field: value}} (a phase's
    ``design`` table is merged key by key), ``stages`` {stage name: {field: value}} (the
    engine merged likewise), and top-level fields ``top``."""
    data = mission.model_dump(exclude_unset=True)
    by_name = {p["name"]: p for p in data["plan"]["phases"]}
    for name, fields in (phases or {}).items():
        spec = by_name[name]
        fields = dict(fields)
        if "design" in fields:
            spec["design"] = {**spec.get("design", {}), **fields.pop("design")}
        spec.update(fields)
    by_stage = {s["name"]: s for s in data["vehicle"]["stages"]}
    for name, fields in (stages or {}).items():
        stage = by_stage[name]
        fields = dict(fields)
        if "engine" in fields:
            stage["engine"] = {**stage["engine"], **fields.pop("engine")}
        stage.update(fields)
    data.update(top)
    return Mission.model_validate(data)


def with_segments(mission: Mission, segments: dict | int) -> Mission:
    """``mission`` with the segment counts ``segments`` ({phase name: n}, or one n for all)."""
    names = mission.plan.names
    counts = segments if isinstance(segments, dict) else dict.fromkeys(names, segments)
    return revised(mission, phases={n: {"segments": k} for n, k in counts.items()})


def quiet(fun, *args, **kwargs):
    """``fun(*args, **kwargs)`` with warnings silenced (Dymos and OpenMDAO setup chatter)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fun(*args, **kwargs)


def solve_cache(missions: dict):
    """A getter ``get(name, segments_factor=1) -> (mission, solve result)`` over
    ``missions`` ({name: function returning the mission}), each solved once on first use."""
    from launchtraj.trajectory.solve import solve

    cache = {}

    def get(name, segments_factor=1):
        key = (name, segments_factor)
        if key not in cache:
            mission = missions[name]()
            cache[key] = mission, quiet(solve, mission, segments_factor=segments_factor)
        return cache[key]

    return get


def series(prob, phase: str, name: str):
    """A phase's timeseries as a flat array."""
    import numpy as np

    return np.ravel(prob.get_val(f"traj.{phase}.timeseries.{name}"))
