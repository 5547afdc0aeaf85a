"""Errors that reach the user as one line: ``file:line: what is wrong``.

Every stage raises :class:`VxpError` for bad input; the CLI prints it and exits 2.
"""

from __future__ import annotations

import logging
import os

log = logging.getLogger("vxp")


class VxpError(Exception):
    """A problem with the user's input, reported without a traceback."""

    def __init__(self, message: str, path: str | os.PathLike | None = None, line: int | None = None):
        super().__init__(message)
        self.message = message
        self.path = None if path is None else str(path)
        self.line = line

    def __str__(self) -> str:
        where = ""
        if self.path is not None:
            where = self.path + (f":{self.line}" if self.line is not None else "") + ": "
        return where + self.message


def warn(message: str, path: str | os.PathLike | None = None, line: int | None = None) -> None:
    """Log a warning in the same ``file:line: message`` form as errors."""
    log.warning("%s", VxpError(message, path, line))
