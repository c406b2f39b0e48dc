"""Helpers shared by the CLI command modules: JSON output, unit options, bearing look-up."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import typer

from bearingsim.catalog import get_entry
from bearingsim.units import parse_quantity


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON (numpy types converted, non-finite numbers as null)."""
    typer.echo(json.dumps(_jsonable(obj), indent=2))


def speed_hz(value: str, field: str = "rpm") -> float:
    """Shaft speed option ("1500", "1500 rpm", "25 Hz") to rev/s [Hz], checked positive."""
    from bearingsim.errors import InputError

    f = parse_quantity(value, "speed", field)
    if f <= 0:
        raise InputError(field, value, "a positive shaft speed, e.g. 1500 rpm or 25 Hz")
    return f


def bearing_entry(name: str):
    """Catalog entry or TOML bearing by name (errors name the ``bearing`` field)."""
    return get_entry(name)


def check_plot(plot: str | None, inputs=()) -> None:
    """Check a ``--plot`` path before the analysis starts (InputError naming ``plot``): a name
    ending in .png (the figure is written as PNG whatever the name says), in an existing,
    writable folder, not one of the ``inputs`` (writing would destroy it). None: no plot."""
    from pathlib import Path

    from bearingsim._files import check_output
    from bearingsim.errors import InputError

    if plot is None:
        return
    if Path(plot).suffix.lower() != ".png":
        raise InputError("plot", plot, "a file name ending in .png")
    check_output(plot, "plot", inputs=inputs, suffix=".png")
