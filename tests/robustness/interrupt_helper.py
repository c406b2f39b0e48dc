"""Run ``bearingsim ARGS...`` for the interrupt tests: ``python interrupt_helper.py MARKER MODE ARGS...``.

Writes ``MARKER.ready`` once the package is imported (the handlers are installed a moment later,
at the start of ``main``), so that a signal sent after it lands in the command, not in Python's
start-up. MODE ``slow-netcdf``: the NetCDF serialisation takes 3 s and begins by writing
``MARKER.writing``; its wait runs in a finalizer (``__del__``), where Python swallows a
KeyboardInterrupt as h5py's weakref callbacks did (issue 15: Ctrl-C there exited 0).
"""

import sys
import time
from pathlib import Path

# The guard matters: process-pool workers import the parent's main script (as __mp_main__).

if __name__ == "__main__":
    marker, mode, args = Path(sys.argv[1]), sys.argv[2], sys.argv[3:]

    import bearingsim.cli  # noqa: E402

    if mode == "slow-netcdf":
        import xarray as xr

        real = xr.Dataset.to_netcdf

        class _SlowFinalizer:
            def __del__(self):
                for _ in range(30):
                    time.sleep(0.1)

        def slow_to_netcdf(self, *a, **k):
            Path(f"{marker}.writing").touch()
            _SlowFinalizer()  # freed at once: its __del__ runs here
            return real(self, *a, **k)

        xr.Dataset.to_netcdf = slow_to_netcdf

    Path(f"{marker}.ready").touch()
    bearingsim.cli.main(args)
