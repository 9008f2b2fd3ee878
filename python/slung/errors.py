"""Errors raised by the slung module."""

import re

__all__ = ["ScenarioError", "RunError", "RunFolderError"]

# The CLI's one-line forms: "FILE:LINE: key 'a.b': message", "FILE: --set a.b: key 'a.b': ...",
# "FILE: message".
_FILE_LINE = re.compile(r"^(.+?):(\d+): ")
_KEY = re.compile(r"key '([^']*)'")


class ScenarioError(ValueError):
    """Bad scenario input: the CLI's message (``str(e)``), and where it is.

    ``file`` is the scenario file (or the name that was given), ``line`` its 1-based line
    number and ``key`` the dotted key (``uav.mass``, ``uavs[1].mass``). ``line`` is None for
    a bad ``set=`` override (it has no line) and ``key`` when the error is about the file as a
    whole (no such file, unreadable YAML).
    """

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message
        file_line = _FILE_LINE.match(message)
        if file_line:
            self.file, self.line = file_line.group(1), int(file_line.group(2))
        else:
            self.file, self.line = message.split(": ", 1)[0], None
        key = _KEY.search(message)
        self.key = key.group(1) if key else None


class RunError(RuntimeError):
    """A run that stopped before its end: non-finite state, a broken model invariant, or a
    Python controller that raised (the message holds its traceback)."""


class RunFolderError(ValueError):
    """A folder that is not a complete run folder (no log.csv or summary.json, a truncated
    log.csv): ``slung.convert`` refuses it, as ``slung convert`` exits 2."""
