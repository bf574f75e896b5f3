"""What every section of the mission model shares: strict pydantic models and declared fields.

Each field is declared once, with its type, unit (in the name: ``_kg``, ``_s``, ``_m``,
``_m2``, ``_kg_s``, ``_deg``, ``_pa``), bounds, default and one-line doc (``Field(...,
description=...)``). pydantic derives from that declaration the validation, the located error
messages (``vehicle.stages.1.dry_mass_kg: must be > 0``) and the docs/config.md tables
(``launchtraj.mission.docs``). The same model is built from Python and loaded from a config
file, so the two cannot disagree.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Section(BaseModel):
    """A section of the mission model: unknown keys are errors, values are never coerced from
    strings or booleans (a ``true`` where a number is expected is an error, not 1.0), and a
    validated model is immutable (change it with ``model_copy(update=...)``)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True,
                              validate_default=True, arbitrary_types_allowed=True)

    def replace(self, **changes):
        """A validated copy with ``changes`` applied (validation runs again)."""
        return type(self).model_validate({**self.model_dump(exclude_unset=False), **changes})
