"""The exception (and the warning) of the fuzzy package."""
from __future__ import annotations


class FISError(ValueError):
    """A fuzzy inference system, or a `.fis` file, that is not valid.

    The message says what is wrong and how to fix it. ``line`` is the 1-based line of the `.fis`
    file it was found on (None when the FIS was built in Python); ``where`` locates the offending
    part of the FIS, e.g. ``("input", 0, "mf", 2)``, ``("output", 1, "range")``, ``("rule", 4)``
    or ``("system", "AndMethod")`` (0-based indices), so an editor can select it.
    """

    def __init__(self, message: str, *, line: int | None = None, source: str | None = None,
                 where: tuple = ()) -> None:
        self.message = message
        self.line = line
        self.source = source
        self.where = tuple(where)
        super().__init__(self._text())

    def _text(self) -> str:
        if self.line is None:
            return f"{self.source}: {self.message}" if self.source else self.message
        place = f"{self.source}, line {self.line}" if self.source else f"line {self.line}"
        return f"{place}: {self.message}"

    def located(self, *, line: int | None, source: str | None) -> FISError:
        """The same error, placed on a line of a file."""
        return FISError(self.message, line=line, source=source, where=self.where)


class FISWarning(UserWarning):
    """A `.fis` file that is odd but readable as MATLAB reads it (a section given twice, extra
    parameters); the message names the line and what was made of it."""
