"""bearingsim: first-principles vibration of rolling-element ball bearings.

The public API is re-exported here; implementation lives in small private-ish modules, one job each
(see DESIGN.md in the shared folder).
"""

__version__ = "0.1.0"

# Everything public is loaded on first use, so that ``import bearingsim`` costs nothing (the
# command line starts fast, and a Ctrl-C during its start-up is caught by ``_entry``); the
# simulation entry point imports numba: ``bearingsim.simulate(bearing, operating, defect, ...)``.
_LAZY = {"Operating": "bearingsim.simulate", "SimulationResult": "bearingsim.simulate",
         "OuterRaceSpall": "bearingsim.defects",
         "BearingsimError": "bearingsim.errors", "InputError": "bearingsim.errors",
         "BallBearing": "bearingsim.geometry",
         "get_bearing": "bearingsim.catalog", "list_bearings": "bearingsim.catalog",
         "load_bearing_toml": "bearingsim.catalog",
         "CharacteristicFrequencies": "bearingsim.kinematics",
         "characteristic_frequencies": "bearingsim.kinematics"}


def __getattr__(name: str):
    import importlib

    if name == "simulate":
        return importlib.import_module("bearingsim.simulate")  # a callable module, see there
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'bearingsim' has no attribute {name!r}")


__all__ = [
    "simulate",
    "Operating",
    "SimulationResult",
    "OuterRaceSpall",
    "__version__",
    "BearingsimError",
    "InputError",
    "BallBearing",
    "get_bearing",
    "list_bearings",
    "load_bearing_toml",
    "CharacteristicFrequencies",
    "characteristic_frequencies",
]
