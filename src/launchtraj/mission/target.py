"""Launch site, start of the flight, target orbit, objective and path constraints."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from launchtraj.mission.base import Section

MIN_ORBIT_ALTITUDE_M = 80.0e3
"""Lowest target (perigee) altitude [m]: below about 80 km drag decays any orbit at once."""


class LaunchSite(Section):
    """The pad. The planar (2D) model flies over the equator due east; in 3D the site is
    anywhere and the launch azimuth comes from the target's inclination or is given."""

    latitude_deg: float = Field(0.0, ge=-85.0, le=85.0, description=(
        "geocentric latitude (the spherical equations are singular at the poles: the flight's "
        "latitude is bounded at 88 deg)"))
    longitude_deg: float = Field(0.0, ge=-180.0, le=360.0, description="east longitude")
    altitude_m: float = Field(0.0, ge=0.0, le=5.0e3, description=(
        "pad altitude above the reference sphere"))
    launch_azimuth_deg: float | None = Field(None, ge=-180.0, le=360.0, description=(
        "3D: launch azimuth, clockwise from north, fixed (default: from target.inclination_deg "
        "and launch_direction, a design variable; without an inclination 90, due east)"))
    launch_sidereal_angle_deg: float | None = Field(None, ge=0.0, lt=360.0, description=(
        "3D: Greenwich sidereal angle at lift-off (the right ascension of the prime meridian, "
        "which fixes the launch time in the sidereal day); none: free, the launch window's "
        "time that puts the node at target.raan_deg"))
    launch_direction: Literal["northerly", "southerly"] = Field("northerly", description=(
        "3D: which of the two azimuths that reach target.inclination_deg (northerly: the "
        "ascending node is passed first)"))


class InitialState(Section):
    """Where the flight starts: at rest on the pad, or in flight (a benchmark start)."""

    kind: Literal["pad", "in_flight"] = Field("pad", description="'pad' or 'in_flight'")
    altitude_m: float | None = Field(None, ge=0.0, description="in flight: altitude")
    speed_m_s: float | None = Field(None, gt=0.0, description=(
        "in flight: speed relative to the rotating planet (> 0: the EOM divide by it)"))
    flight_path_angle_deg: float | None = Field(None, ge=-90.0, le=90.0, description=(
        "in flight: flight-path angle"))

    @model_validator(mode="after")
    def _complete(self):
        keys = ("altitude_m", "speed_m_s", "flight_path_angle_deg")
        given = [k for k in keys if getattr(self, k) is not None]
        if self.kind == "in_flight" and len(given) != 3:
            raise ValueError(f"kind = 'in_flight' needs {list(keys)}")
        if self.kind == "pad" and given:
            raise ValueError(f"kind = 'pad' starts at rest: remove {given}")
        return self


class Target(Section):
    """The orbit the ascent ends on (osculating, at insertion)."""

    kind: Literal["circular", "perigee_apogee", "elements"] = Field("circular", description=(
        "'circular' (altitude_m), 'perigee_apogee' (insertion at the perigee) or 'elements' "
        "(semi_major_axis_m, eccentricity; insertion at the perigee)"))
    altitude_m: float | None = Field(None, description="circular orbit altitude")
    perigee_altitude_m: float | None = Field(None, description="perigee altitude")
    apogee_altitude_m: float | None = Field(None, description="apogee altitude")
    semi_major_axis_m: float | None = Field(None, gt=0.0, description=(
        "elements: semi-major axis (from the planet centre)"))
    eccentricity: float | None = Field(None, ge=0.0, lt=1.0, description=(
        "elements: eccentricity"))
    inclination_deg: float | None = Field(None, ge=0.0, le=180.0, description=(
        "3D: inclination of the orbit plane, constrained at insertion (none: the launch "
        "azimuth decides it)"))
    raan_deg: float | None = Field(None, ge=0.0, lt=360.0, description=(
        "3D: right ascension of the ascending node, from the equinox (with "
        "launch_site.launch_sidereal_angle_deg free, it sets the launch time)"))
    argument_of_perigee_deg: float | None = Field(None, ge=0.0, lt=360.0, description=(
        "3D, eccentric targets: argument of perigee of the orbit inserted into (the "
        "transfer orbit of a plan with a 'transfer' end), constrained at insertion"))
    insertion_point: Literal["perigee", "free"] = Field("perigee", description=(
        "3D, eccentric targets: 'perigee' inserts at the perigee (radius, speed, horizontal "
        "velocity); 'free' anywhere on the orbit (its energy and angular momentum held, the "
        "true anomaly free)"))
    circularization: Literal["none", "impulsive"] = Field("none", description=(
        "perigee_apogee: 'impulsive' adds an impulsive circularization burn at the apogee by "
        "the last stage (its propellant from the rocket equation); a finite burn is a plan "
        "with a 'transfer' end, a coast to the apoapsis and a burn ending on the orbit"))

    @model_validator(mode="after")
    def _complete(self):
        elements = ("semi_major_axis_m", "eccentricity")
        if self.kind == "elements":
            missing = [k for k in elements if getattr(self, k) is None]
            if missing:
                raise ValueError(f"kind = 'elements' needs {missing}")
            if self.altitude_m is not None:
                raise ValueError("kind = 'elements' takes semi_major_axis_m and eccentricity, "
                                 "not altitude_m")
            if self.circularization != "none":
                raise ValueError("circularization applies to perigee_apogee targets")
            if self.perigee_altitude_m is None:  # a Target alone: the mission fills them in
                return self
            return self._reachable_altitude()
        if any(getattr(self, k) is not None for k in elements):
            raise ValueError(f"{list(elements)} belong to kind = 'elements'")
        if self.kind == "circular":
            if self.circularization != "none":
                raise ValueError("circularization applies to perigee_apogee targets")
            if self.altitude_m is None:
                raise ValueError("kind = 'circular' needs altitude_m")
            if self.perigee_altitude_m is not None or self.apogee_altitude_m is not None:
                raise ValueError("kind = 'circular' takes altitude_m only")
        else:
            if self.perigee_altitude_m is None or self.apogee_altitude_m is None:
                raise ValueError("kind = 'perigee_apogee' needs perigee_altitude_m and "
                                 "apogee_altitude_m")
            if self.altitude_m is not None:
                raise ValueError("kind = 'perigee_apogee' takes perigee_altitude_m and "
                                 "apogee_altitude_m, not altitude_m")
            if self.circularization == "impulsive" and \
                    self.apogee_altitude_m == self.perigee_altitude_m:
                raise ValueError("circularization = 'impulsive' of a circular orbit does "
                                 "nothing: use kind = 'circular'")
            if self.apogee_altitude_m < self.perigee_altitude_m:
                raise ValueError(f"apogee_altitude_m ({self.apogee_altitude_m}) is below "
                                 f"perigee_altitude_m ({self.perigee_altitude_m})")
        return self._reachable_altitude()

    def _reachable_altitude(self):
        if self.perigee_altitude < MIN_ORBIT_ALTITUDE_M:
            raise ValueError(f"target altitude {self.perigee_altitude:g} m is below "
                             f"{MIN_ORBIT_ALTITUDE_M:g} m, where drag decays any orbit")
        return self

    @property
    def perigee_altitude(self) -> float:
        return self.altitude_m if self.kind == "circular" else self.perigee_altitude_m

    @property
    def apogee_altitude(self) -> float:
        return self.altitude_m if self.kind == "circular" else self.apogee_altitude_m

    def with_radius(self, planet_radius: float) -> Target:
        """An 'elements' target with its perigee and apogee altitudes above ``planet_radius``
        (r_p, r_a = a (1 -+ e)); any other target unchanged. ``Mission`` calls it."""
        if self.kind != "elements":
            return self
        a, e = self.semi_major_axis_m, self.eccentricity
        return Target(**{**self.model_dump(exclude_unset=True),
                         "perigee_altitude_m": a * (1.0 - e) - planet_radius,
                         "apogee_altitude_m": a * (1.0 + e) - planet_radius})

    def insertion(self, planet, which: str = "perigee") -> dict:
        """Radius [m], speed relative to the rotating planet [m/s] and flight-path angle [rad]
        at the perigee (or apogee) of the target, flown eastward over the equator.

        Vis-viva v^2 = mu (2 / r - 1 / a); the relative speed subtracts the planet's rotation
        at that radius, w r (the seed's table 3 subtracts w R, 14.5 m/s too fast at 200 km).
        """
        r_p = planet.radius + self.perigee_altitude
        r_a = planet.radius + self.apogee_altitude
        r = r_p if which == "perigee" else r_a
        a = 0.5 * (r_p + r_a)
        v = math.sqrt(planet.mu * (2.0 / r - 1.0 / a))
        return {"radius": r, "speed": v - planet.rotation_rate * r, "flight_path_angle": 0.0,
                "inertial_speed": v}

    def circularization_delta_v(self, planet) -> float:
        """Inertial delta-v [m/s] of the burn at the apogee that circularizes the orbit:
        sqrt(mu / r_a) - v_a, v_a from vis-viva."""
        apo = self.insertion(planet, "apogee")
        v_apo = apo["speed"] + planet.rotation_rate * apo["radius"]
        return math.sqrt(planet.mu / apo["radius"]) - v_apo

    def circular_at_apogee(self) -> Target:
        """The circular orbit at this target's apogee (after a circularization burn)."""
        return Target(kind="circular", altitude_m=self.apogee_altitude)


class PathConstraints(Section):
    """Limits held at every node of every phase (none by default)."""

    max_dynamic_pressure_pa: float | None = Field(None, gt=0.0, description=(
        "largest dynamic pressure"))
    max_q_alpha_pa_deg: float | None = Field(None, gt=0.0, description=(
        "largest |dynamic pressure x angle of attack|"))
    max_axial_acceleration_g: float | None = Field(None, gt=0.0, description=(
        "largest axial acceleration (thrust - drag) / mass, in g0"))


Objective = Literal["min_propellant", "min_gross_mass", "max_payload", "max_final_mass"]
OBJECTIVES = {
    "min_propellant": "minimum propellant loaded (free propellant loads, payload fixed)",
    "min_gross_mass": "minimum gross lift-off mass (free propellant loads, payload fixed)",
    "max_payload": "maximum payload mass (payload free)",
    "max_final_mass": "maximum mass on the target orbit (payload and loads as given): the "
                      "propellant the last stage has left",
}
