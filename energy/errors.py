"""The errors of every truckdrone package, in one module at the lowest layer.

Every error truckdrone raises on purpose derives from :class:`TruckdroneError`;
every error caused by user input (a bad spec, an unknown name, a malformed
file) from :class:`InputError`, so that the command line reports it in one
line and exits with status 2 while genuine bugs still raise tracebacks.

* :class:`InputError` — bad input in general;
  * :class:`SpecError` — a specification or problem field holds an invalid value;
  * :class:`UnknownNameError` — a model, preset or vehicle name is not known;
  * :class:`FormatError` — a file does not follow its format (file, line, field);
    * :class:`SolutionError` — a solution file names what its problem lacks.
"""

from __future__ import annotations


class TruckdroneError(Exception):
    """Base class of every error truckdrone raises on purpose."""


class InputError(TruckdroneError, ValueError):
    """Base class of all errors caused by user input."""


class SpecError(InputError):
    """A drone, battery or environment specification holds an invalid value.

    Parameters
    ----------
    field : str
        Name of the offending field, e.g. ``"battery_mass_kg"``.
    message : str
        What is wrong with it.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"{field}: {message}")


class UnknownNameError(InputError):
    """A model, preset or vehicle name is not known.

    Parameters
    ----------
    kind : str
        What was looked up, e.g. ``"energy model"``.
    name : str
        The name given.
    known : iterable of str
        The names that exist.
    """

    def __init__(self, kind: str, name: str, known):
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        super().__init__(f"unknown {kind} {name!r}; known: {', '.join(self.known)}")


class FormatError(InputError):
    """A file does not follow its format.

    Parameters
    ----------
    path : str or Path
        The file.
    message : str
        What is wrong.
    line : int, optional
        1-based line number.
    field : str, optional
        Column or key name.
    """

    def __init__(self, path, message: str, line: int | None = None, field: str | None = None):
        self.path = str(path)
        self.line = line
        self.field = field
        where = self.path + (f", line {line}" if line is not None else "") + (f", field {field!r}" if field else "")
        super().__init__(f"{where}: {message}")


class SolutionError(FormatError):
    """A solution file is well formed but names nodes, drones or sorties that cannot exist."""
