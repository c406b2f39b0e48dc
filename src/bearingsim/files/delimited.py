"""Delimited text (CSV, TSV, whitespace): one column of samples, fs given or from a time column."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from bearingsim.errors import InputError
from bearingsim.files.base import Signal, check_file, check_fs, check_samples, check_size, unreadable
from bearingsim.files.netcdf import DEFAULT_VARIABLES
from bearingsim.files.timeaxis import fs_from_times

_TIME_NAMES = ("time", "t", "time_s", "time [s]", "time(s)", "time (s)", "seconds", "s")
_UNIT_IN_NAME = re.compile(r"[\[(]\s*([^\])]+?)\s*[\])]\s*$")


def _sniff(first_line: str) -> str | None:
    """Delimiter of the file: ',', ';', tab, or None for runs of whitespace."""
    for d in (",", ";", "\t"):
        if d in first_line:
            return d
    return None


def _split_words(line: str) -> list[str]:
    """Fields of a whitespace-delimited line, a bracketed unit kept with its name: the header
    ``time [s]  accel [g]`` is two columns, not four (``accel [g]`` is how a column states its
    unit, and a one-column file's header would otherwise read as two names)."""
    out: list[str] = []
    for word in line.split():
        if out and word[:1] in "[(" and not _is_number(out[-1]):
            out[-1] = f"{out[-1]} {word}"
        else:
            out.append(word)
    return out


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def read_csv(path, *, fs=None, column: str | int | None = None, time_column: str | int | None = None) -> Signal:
    """Read one column of a delimited text file.

    Parameters
    ----------
    path : str or Path
        The file (``.csv``, ``.tsv``, ``.txt``); a header row with column names is optional.
        A unit in brackets at the end of a name (``accel [g]``) becomes the signal's unit.
    fs : float or str, optional
        Sampling rate [Hz]. Without it the rate comes from the time column.
    column : str or int, optional
        Column by name (header) or 0-based index; default: ``accel_y`` or ``acceleration_y``
        if present (as for NetCDF), else the first column that is not time.
    time_column : str or int, optional
        Column of sample times [s]; default: a column named ``time`` or ``t`` if present.

    Returns
    -------
    Signal
    """
    p = check_file(path)
    try:
        with open(p, encoding="utf-8-sig") as fh:  # -sig: a UTF-8 BOM is not part of the first name
            first = fh.readline()
            while first and not first.strip():
                first = fh.readline()
    except (UnicodeDecodeError, OSError) as exc:
        raise unreadable(p, "text file", exc) from exc
    if not first.strip():
        raise InputError("file", str(path), "a text file with at least one row of numbers")
    delim = _sniff(first)
    tokens = [t.strip().strip('"').strip("'") for t in (first.split(delim) if delim else _split_words(first))]
    header = not all(_is_number(t) for t in tokens if t)
    names = tokens if header else [str(i) for i in range(len(tokens))]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # e.g. "input contained no data": an error of the file
            data = np.loadtxt(p, delimiter=delim, skiprows=1 if header else 0, ndmin=2, dtype=np.float64,
                              encoding="utf-8-sig")
    except (ValueError, UnicodeDecodeError, UserWarning) as exc:
        raise unreadable(p, "numeric delimited text file", exc) from exc
    check_size(int(data.shape[0]), "file", p)
    if data.shape[0] == 0:
        raise InputError("file", str(path), "a text file with at least two rows of numbers")
    if data.shape[1] != len(names):
        raise InputError("file", str(path), f"{len(names)} columns in every row")

    def index_of(sel, field: str) -> int:
        if isinstance(sel, (int, np.integer)) or (isinstance(sel, str) and sel.strip().lstrip("-").isdigit()
                                                  and sel.strip() not in names):
            i = int(sel)
            if not 0 <= i < len(names):
                raise InputError(field, sel, f"a column index 0..{len(names) - 1} or one of {', '.join(names)}")
            return i
        if sel in names:
            return names.index(sel)
        raise InputError(field, sel, "one of " + ", ".join(names) + f" or an index 0..{len(names) - 1}")

    t_idx = None
    if time_column is not None:
        t_idx = index_of(time_column, "time_column")
    elif header:
        for i, n in enumerate(names):
            if n.lower() in _TIME_NAMES:
                t_idx = i
                break
    if column is None:
        candidates = [i for i in range(len(names)) if i != t_idx]
        if not candidates:
            raise InputError("column", None, "a data column besides the time column")
        # The same default as a simulation file (netcdf.DEFAULT_VARIABLES: the vertical
        # acceleration), so that a CSV export of a NetCDF file reads the same channel; else the
        # first data column. The reader records which (metadata "column_default").
        preferred = [i for i in candidates if names[i].lower() in DEFAULT_VARIABLES]
        c_idx = preferred[0] if preferred else candidates[0]
    else:
        c_idx = index_of(column, "column")
    if c_idx == t_idx:
        raise InputError("column", column, "a data column, not the time column")
    name = names[c_idx]
    x = check_samples(data[:, c_idx], f"column {name}")
    if fs is not None:
        fs_hz = check_fs(fs)
    elif t_idx is not None:
        fs_hz = fs_from_times(data[:, t_idx], f"column {names[t_idx]}")
    else:
        raise InputError("fs", None, "a sampling rate (the file has no time column)")
    m = _UNIT_IN_NAME.search(name) if header else None
    units = m.group(1) if m else ""
    meta = {"format": "csv", "columns": names, "column": name, "column_default": column is None,
            "time_column": names[t_idx] if t_idx is not None else None}
    return Signal(samples=x, fs=fs_hz, units=units, channel=name, shaft_hz=None, metadata=meta,
                  source=str(Path(path)))
