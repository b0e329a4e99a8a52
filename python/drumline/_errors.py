"""The exceptions of drumline (raised by the native module too)."""

from __future__ import annotations


class CaseError(ValueError):
    """A case refused before any work: which key, why, and where it is written.

    ``str(e)`` is the command line's message (``file:line:column: `key`: reason``);
    ``key`` is the dotted key path (empty for whole-file problems); ``line`` and
    ``column`` (1-based) and ``file`` say where the key is written, ``None`` for a value
    given by an override or not written at all.
    """

    def __init__(self, message, key="", line=None, column=None, file=None):
        super().__init__(message)
        self.key = key
        self.line = line
        self.column = column
        self.file = file


class SolverError(RuntimeError):
    """The integration stopped early (too many steps, a diverging solution, ...).

    ``t_reached`` is the time of the last sample; ``result`` the partial
    :class:`drumline.Result` (every sample up to the failure, the summary with
    ``status = "failed"`` and the reason).
    """

    def __init__(self, message, t_reached, result):
        super().__init__(message)
        self.t_reached = t_reached
        self.result = result
