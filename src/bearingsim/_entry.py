"""The console script's entry point: ``bearingsim`` = :func:`bearingsim.cli.main`.

A module that imports nothing until it runs, so that a Ctrl-C while the command line is still
importing its libraries (typer, numpy: a few hundred milliseconds) ends with one line and exit
status 130, like a Ctrl-C later on, instead of a traceback.
"""

import sys


def main() -> None:
    try:
        from bearingsim.cli import main as cli_main
    except KeyboardInterrupt:
        sys.stderr.write("interrupted (while starting)\n")
        raise SystemExit(130) from None
    cli_main()
