"""The console script's entry point: ``bearingsim`` = :func:`bearingsim.cli.main`.

A module that imports nothing heavy until it runs, so that a Ctrl-C while the command line is
still starting (the script's own lines after this import, then typer and numpy: a few hundred
milliseconds) ends with one line and exit status 130, like a Ctrl-C later on, instead of a
traceback.
"""

import signal
import sys


def _interrupted_while_starting(signum, frame):
    sys.stderr.write("interrupted (while starting)\n")
    raise SystemExit(130)


# Installed at import, not in main(): the generated console script runs a line of its own
# (``sys.argv[0] = ...``) between importing this module and calling main(), and a Ctrl-C there
# raised KeyboardInterrupt with a traceback. Only when Ctrl-C has its default meaning: a process
# started with SIGINT ignored (nohup, a background job) keeps ignoring it.
_STARTUP_HANDLER = signal.getsignal(signal.SIGINT) is signal.default_int_handler
if _STARTUP_HANDLER:
    signal.signal(signal.SIGINT, _interrupted_while_starting)


def main() -> None:
    from bearingsim.cli import main as cli_main

    if _STARTUP_HANDLER:  # from here on the command line's own handling of KeyboardInterrupt
        signal.signal(signal.SIGINT, signal.default_int_handler)
    cli_main()
