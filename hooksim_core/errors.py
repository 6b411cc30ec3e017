"""One exception base for hooksim: its message is what the command line prints (no traceback)."""

from __future__ import annotations

from collections.abc import Callable


class HooksimError(Exception):
    """A problem the user can fix (bad input, missing file); the message says what and where."""


class InputError(HooksimError):
    """A description file or a command-line value is missing, malformed or out of its allowed range."""


class DivergenceError(HooksimError):
    """The time integration left the model's range of validity (non-finite state or excessive load swing)."""


def read_text(read: Callable[[], bytes], source: str, what: str, note: str = "") -> str:
    """The UTF-8 text that ``read()`` returns; a missing, unreadable or undecodable file raises InputError
    naming ``source`` (what: e.g. "an offsets file"; note: appended to the encoding message)."""
    try:
        raw = read()
    except FileNotFoundError:
        raise InputError(f"{source}: file not found") from None
    except IsADirectoryError:
        raise InputError(f"{source}: is a directory, not {what}") from None
    except OSError as exc:
        raise InputError(f"{source}: cannot read the file: {exc.strerror or exc}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{source}: not a UTF-8 text file (undecodable byte at offset {exc.start}){note}"
        ) from None
