"""Output paths checked before the work that fills them: a bad ``--out`` fails at once, not
after a run of minutes whose results it then loses."""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ridecast.errors import InputError


def _write_probe(folder: Path) -> str | None:
    """Why no file can be made in ``folder`` (None: one can). A temporary file is made and
    removed: permissions alone do not tell (root may write anywhere but in /proc or a
    read-only file system)."""
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        return str(error.strerror or error)
    return None


def _named(directory: str | Path, option: str) -> Path:
    """``directory`` as a Path; an empty name is refused (Path('') is the working folder)."""
    if not str(directory).strip():
        raise InputError(f"{option} {str(directory)!r}: an empty or blank name; give a folder")
    return Path(directory)


def prepare_directory(directory: str | Path, option: str = "--out") -> Path:
    """Create ``directory`` (and parents) now and check that files can be written in it."""
    directory = _named(directory, option)
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{option} {str(directory)!r}: is a file, not a directory")
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"{option} {str(directory)!r}: cannot create ({error})") from None
    reason = _write_probe(directory)
    if reason is not None:
        raise InputError(f"{option} {str(directory)!r}: cannot write in it ({reason})")
    return directory


@contextmanager
def directory_for_run(directory: str | Path, option: str = "--out") -> Iterator[Path]:
    """:func:`prepare_directory` now, for a run in the ``with`` block; if the run fails, the
    folders this made are removed again while empty (a failed run leaves no empty folders)."""
    path = _named(directory, option)
    absolute = path.absolute()
    made = [folder for folder in (absolute, *absolute.parents) if not folder.exists()]
    prepare_directory(path, option)  # its messages name the folder as given
    try:
        yield path
    except BaseException:
        for folder in made:  # deepest first
            if any(folder.iterdir()):
                break
            folder.rmdir()
        raise


#: A CSV column named with its unit in the header, ``travel [mm]`` or ``travel (mm)`` (rig
#: records and road files).
HEADER_UNIT = re.compile(r"^(?P<column>[A-Za-z_]+)\s*[\[(]\s*(?P<unit>[^\])]*?)\s*[\])]$")


def wrong_delimiter(header: list[str]) -> str | None:
    """Why a CSV header read as ``header`` (its comma-separated fields) is no comma-separated
    header, if it is one field holding semicolons or tabs (a spreadsheet's export in a
    locale with decimal commas): a one-line hint; None otherwise."""
    if len(header) != 1:
        return None
    for delimiter, name in ((";", "semicolons"), ("\t", "tabs")):
        if delimiter in header[0]:
            return (
                f"the header {header[0]!r} is separated by {name}, not commas: the file must "
                "be comma-separated (CSV) with a point as the decimal mark"
            )
    return None


def without_trailing_comma(fields: list[str], header: list[str] | None) -> list[str]:
    """A CSV line's ``fields`` without a spreadsheet's trailing comma: its empty last field
    dropped on the header (``header`` None) or on a row with one field more than the
    ``header``. A row's empty last value under a column stays, a gap for the reader to name
    ("0.1,0.001," had read "2 fields, the header has 3", as a row cut short)."""
    trailing = len(fields) > 1 and not fields[-1].strip()
    if trailing and (header is None or len(fields) > len(header)):
        return fields[:-1]
    return fields


def output_file_problems(
    path: str, option: str = "--out", extensions: tuple[str, ...] | None = None
) -> list[str]:
    """What stops ``path`` from being written (empty: nothing): a name without one of
    ``extensions`` (lower case, with the dot), a folder that does not exist or takes no
    files, an existing directory of that name."""
    problems = []
    if extensions is not None and not path.lower().endswith(extensions):
        problems.append(f"{option} {path!r}: the file name must end in {' or '.join(extensions)}")
    folder = Path(os.path.abspath(path)).parent
    if not folder.is_dir():
        problems.append(f"{option} {path!r}: no folder {folder}")
    elif os.path.isdir(path):
        problems.append(f"{option} {path!r}: is a directory")
    else:
        reason = _write_probe(folder)
        if reason is not None:
            problems.append(f"{option} {path!r}: cannot write in {folder} ({reason})")
    return problems
