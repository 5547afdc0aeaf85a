"""The one way settings dataclasses are made from a domain's YAML section."""

from __future__ import annotations

from dataclasses import fields


class Settings:
    """Mixin for the settings dataclasses (tracker, facts, solver, window).

    ``CHOICES`` names the fields that take one of a few words; a wrong word is a ``ValueError``
    that starts with the field's name (the domain loader and the CLI turn it into one line).
    """

    CHOICES: dict = {}

    def __post_init__(self):
        for name, allowed in self.CHOICES.items():
            value = getattr(self, name)
            if value not in allowed:
                raise ValueError(f"{name}: {value!r}, expected one of {', '.join(map(repr, allowed))}")

    @classmethod
    def from_dict(cls, d: dict):
        """Build from a YAML section; an unknown key raises ``KeyError`` with its name (the
        domain loader reports it with the file first, see ``vxp.domains``)."""
        unknown = set(d) - {f.name for f in fields(cls)}  # type: ignore[arg-type]  # subclasses are dataclasses
        if unknown:
            raise KeyError(sorted(unknown)[0])
        return cls(**d)
