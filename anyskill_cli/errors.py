"""User-facing errors: one sentence naming the file or flag and the fix."""

from __future__ import annotations


class AnyskillError(Exception):
    """An error caused by the user's input; the CLI prints it as one line and exits with code 2."""


class InputFileError(AnyskillError):
    """A file that cannot be read: carries the path and, when known, the line number."""

    def __init__(self, path: str, message: str, line: int | None = None):
        self.path = str(path)
        self.line = line
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")
