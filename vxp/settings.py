"""The one way settings dataclasses are made from a domain's YAML section."""

from __future__ import annotations

from dataclasses import fields


class Settings:
    """Mixin for the settings dataclasses (tracker, facts, solver, window)."""

    @classmethod
    def from_dict(cls, d: dict):
        """Build from a YAML section; an unknown key raises ``KeyError`` with its name (the
        domain loader reports it with the file first, see ``vxp.domains``)."""
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise KeyError(sorted(unknown)[0])
        return cls(**d)
