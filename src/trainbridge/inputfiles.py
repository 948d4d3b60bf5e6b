"""Input files read with bounded cost: the one reader of case, train, study and profile files.

Every failure is one :class:`~trainbridge.errors.InputError` naming the field
(``case``, ``train.file``, ``track.profile``, ``study``...): a missing file, a
folder, a device or a pipe (which could block or never end), a file larger than
the limit, bytes that are not UTF-8 text, malformed TOML, or any other OS error.
Checks of the files a command is about to write are :mod:`trainbridge.io.paths`.

This module is a leaf: it imports only the errors.
"""

from __future__ import annotations

import contextvars
import os
import stat
import tomllib
from contextlib import contextmanager
from pathlib import Path

from .errors import InputError

MAX_TEXT_BYTES = 10_000_000
"""Largest case, train or study file [bytes] (10 MB; the largest built-in train file is about 10 kB)."""

MAX_PROFILE_BYTES = 200_000_000
"""Largest rail profile CSV [bytes] (200 MB, about 5 million samples)."""


_ONLY_IN: contextvars.ContextVar = contextvars.ContextVar("trainbridge_only_files_in", default=None)


@contextmanager
def only_files_in(folder):
    """Within this block, every file read here must be a plain file directly in ``folder``.

    The web server reads a case so: the case may read only the files uploaded with it
    (:mod:`trainbridge.web.paths` checks the names first; this is the fence behind).
    A refusal names only the file's name, the same whether or not it exists.
    """
    token = _ONLY_IN.set(Path(folder).resolve())
    try:
        yield
    finally:
        _ONLY_IN.reset(token)


def _fence(p: Path, field: str) -> None:
    base = _ONLY_IN.get()
    if base is None:
        return
    try:
        ok = not p.is_symlink() and p.resolve().parent == base
    except (OSError, ValueError):
        ok = False
    if not ok:
        raise InputError(field, f"{p.name!r} is not a file uploaded with this case (give the plain "
                                "name of an uploaded file; the server reads no other file)")


def _quoted(path) -> str:
    return repr(str(path))


def _why(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def read_bytes(path, field: str, max_bytes: int = MAX_TEXT_BYTES) -> bytes:
    """The bytes of the regular file ``path``; InputError naming ``field`` otherwise."""
    p = Path(path)
    _fence(p, field)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise InputError(field, f"file not found: {_quoted(p)}") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the name
        reason = _why(exc) if isinstance(exc, OSError) else "invalid file name"
        raise InputError(field, f"cannot read {_quoted(p)}: {reason}") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(field, f"{_quoted(p)} is a folder, expected a file")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(field, f"{_quoted(p)} is not a regular file (a device, a pipe or a socket)")
    too_large = f"larger than the {max_bytes:,} bytes an input file may have"
    if st.st_size > max_bytes:
        raise InputError(field, f"{_quoted(p)} has {st.st_size:,} bytes, {too_large}")
    try:
        with open(p, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(field, f"cannot read {_quoted(p)}: {_why(exc)}") from None
    if len(data) > max_bytes:
        raise InputError(field, f"{_quoted(p)} grew while being read, {too_large}")
    return data


def read_text(path, field: str, max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of ``path`` (a BOM is dropped); binary files refused naming the first bad byte."""
    data = read_bytes(path, field, max_bytes)
    nul = data.find(b"\x00")
    if nul >= 0:
        raise InputError(field, f"{_quoted(path)} is not a text file (a NUL byte at offset {nul})")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(
            field,
            f"{_quoted(path)} is not a text file (byte 0x{data[exc.start]:02x} at offset "
            f"{exc.start} is not UTF-8)",
        ) from None


def parse_toml(text: str, field: str, path=None) -> dict:
    """The tables of the TOML ``text``; InputError naming ``field`` (and ``path``, if given)
    with the line and column of a syntax error."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        where = "" if path is None else f" in {_quoted(path)}"
        raise InputError(field, f"malformed TOML{where}: {exc}") from None
    except RecursionError:  # arrays or inline tables nested thousands deep
        where = "" if path is None else f" in {_quoted(path)}"
        raise InputError(field, f"malformed TOML{where}: values nested too deep") from None


def read_toml(path, field: str, max_bytes: int = MAX_TEXT_BYTES) -> dict:
    """The tables of the TOML file ``path``, read with :func:`read_text`."""
    return parse_toml(read_text(path, field, max_bytes), field, path)
