"""Files a case sent over HTTP may read: only the uploads that came with it.

Every value of the case that names a file, at any depth, is checked before the case
is parsed: the values of keys named ``file``, ``profile`` or ``*_file`` (``[train]
file``, ``[train.second] file``, ``[bridge] file``, ``[track] profile``...) and every
text value ending in ``.toml`` or ``.csv`` (``[train] name = "t.toml"``, ``[train.second]
name``, ``[check] trains``...). Each must be the plain name of a file in the
request's upload folder; anything else (absolute paths, ``..``, folders, symlinks,
names not uploaded) is refused with one :class:`~trainbridge.errors.InputError`
naming the field, with the same words whether or not such a file exists on the
server, so that the answer tells nothing about the server's files.

A second fence stands behind the first: the library reads the case inside
:func:`trainbridge.inputfiles.only_files_in` the upload folder, so a file key this
list does not know is refused too.
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath

from ..errors import InputError

UPLOAD_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,99}$")
"""An upload's file name: letters, digits, ``.``, ``_``, ``-``; no folder part."""

FILE_KEYS = ("file", "profile")
"""Keys whose value is a file name (and every key ending in ``_file``)."""

FILE_SUFFIXES = (".toml", ".csv")
"""A text value ending so is read as a file (a train file given as a name, a table)."""


def check_upload_name(name: str) -> str:
    """``name`` if it is a valid upload file name, else InputError ``upload``."""
    if not isinstance(name, str) or not UPLOAD_NAME.match(name) or ".." in name:
        raise InputError(
            "upload", f"file names may use letters, digits, '.', '_' and '-' only, got {name!r}"
        )
    return name


def _is_file_key(key) -> bool:
    return isinstance(key, str) and (key in FILE_KEYS or key.endswith("_file"))


def _names_a_file(value) -> bool:
    return isinstance(value, str) and value.strip().lower().endswith(FILE_SUFFIXES)


def file_fields(data, prefix: str = ""):
    """``(field, value)`` of every value of the parsed case ``data`` that names a file.

    The field is the dotted key (``train.second.file``); a list yields each entry
    under the key's name. Values of file keys are yielded whatever their type (a
    number is then refused as not a file name).
    """
    if not isinstance(data, dict):
        return
    for key, value in data.items():
        field = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from file_fields(value, field + ".")
            continue
        entries = value if isinstance(value, list) else [value]
        for v in entries:
            if isinstance(v, dict):
                yield from file_fields(v, field + ".")
            elif _is_file_key(key) or _names_a_file(v):
                yield field, v


def _not_uploaded(field: str, value) -> InputError:
    return InputError(
        field, f"{value!r} is not a file uploaded with this case (give the plain name of an "
               "uploaded file; the server reads no other file)"
    )


def resolve_upload(field: str, value, upload_dir) -> Path:
    """The file of ``upload_dir`` that ``value`` names; InputError ``field`` otherwise.

    Every refusal of a text value has the same words (see the module docstring).
    """
    if not isinstance(value, str) or not value.strip():
        raise InputError(field, f"expected a file name, got {value!r}")
    text = value.strip()
    if upload_dir is None or not UPLOAD_NAME.match(text) or ".." in text:
        raise _not_uploaded(field, value)
    base = Path(upload_dir).resolve()
    path = base / PurePosixPath(text).name
    try:
        inside = not path.is_symlink() and path.resolve().parent == base and path.is_file()
    except (OSError, ValueError):
        inside = False
    if not inside:
        raise _not_uploaded(field, value)
    return path


def check_case_paths(data: dict, upload_dir) -> None:
    """Refuse any file named by the parsed case ``data`` that is not one of its uploads."""
    for field, value in file_fields(data):
        resolve_upload(field, value, upload_dir)
