"""The exceptions warpkit raises (the C++ library's errors, docs/errors.md)."""

from typing import Optional


class InputError(ValueError):
    """Bad input: a malformed file, a wrong rig field, NaN, a degenerate curve...

    ``str(error)`` is the CLI's one-line message with the file and place in front, e.g.
    ``rig.json: deformers[1].rate: expected a number, got "fast"``.

    Attributes:
        file: the file name (the path given, or "<rig>" / "<mesh>" for text parsed in memory).
        line: the 1-based line number, or None.
        path: the JSON path (``deformers[1].rate``), or None.
        byte: the byte offset (binary formats), or None.
        reason: the message without the file and place.
    """

    def __init__(self, message: str, file: str = "", line: Optional[int] = None,
                 path: Optional[str] = None, byte: Optional[int] = None,
                 reason: Optional[str] = None) -> None:
        super().__init__(message)
        self.file = file
        self.line = line
        self.path = path
        self.byte = byte
        self.reason = message if reason is None else reason

    def __reduce__(self):
        # Pickled with its attributes (a warpkit.dask worker's error reaches the client whole).
        return (type(self), (str(self), self.file, self.line, self.path, self.byte, self.reason))


class Error(RuntimeError):
    """A failed operation that is not about an input file."""


class LossError(Error):
    """A format cannot hold what the mesh has (e.g. texture coordinates into STL)."""


class Cancelled(Error):
    """The operation was cancelled (Ctrl-C raises KeyboardInterrupt instead)."""
