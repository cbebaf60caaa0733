"""``parafsi <command>``: the only place that prints, configures logging and shows progress.

Each command lives in its own module ``parafsi.cli._<name>`` with ``add_args(parser)`` and
``run(args) -> int``; :data:`COMMANDS` is the registry ``main`` reads.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
import warnings
from collections.abc import Sequence

from .. import __version__
from .._exceptions import ParafsiError

__all__ = ["COMMANDS", "main"]

#: command name -> (module, one-line help). Order is the order shown in ``--help``.
COMMANDS: dict[str, tuple[str, str]] = {
    "mesh": ("parafsi.cli._mesh", "canopy, lines, payload and ALE air-box meshes (.vtu), "
                                  "quality report and preview"),
    "decks": ("parafsi.cli._decks", "LS-DYNA keyword decks for every case, manifest.csv and "
                                    "Slurm/local job scripts"),
    "solve": ("parafsi.cli._solve", "run every case of a deck/sweep dir: embedded inflation "
                                    "model, LS-DYNA locally, or the Slurm job array"),
    "post": ("parafsi.cli._post", "post-process LS-DYNA or embedded runs: summary.csv, "
                                  "histories and inflation plots"),
    "fit": ("parafsi.cli._fit", "fit the AeroTable (C_T, C_N, C_m with 1-sigma, opening "
                                "model) from a summary dir; report and plots"),
    "predict": ("parafsi.cli._predict", "9-DOF impact prediction, Monte Carlo target circle "
                                        "and GO/NO-GO release decision"),
    "plan": ("parafsi.cli._plan", "where to release: release regions (GO rule and "
                                  "probability of landing inside), CARP, release window"),
    "watch": ("parafsi.cli._watch", "online ground station: live GPS and wind in, impact "
                                    "circle and GO/NO-GO per fix out (JSON lines)"),
    "demo": ("parafsi.cli._demo", "the whole chain on the bundled example (meshes, decks, "
                                  "embedded runs, AeroTable, two airdrops) into report.html"),
}


#: Output-folder options of the commands (``-o ''`` is refused for all of them).
_OUTPUT_OPTIONS = ("out", "output")


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="parafsi",
        description="DGB parachute meshes, LS-DYNA inflation decks, post-processing, "
                    "aero surrogates and impact-point prediction.")
    parser.add_argument("--version", action="version", version=f"parafsi {__version__}")
    verbosity = parser.add_mutually_exclusive_group()
    verbosity.add_argument("-v", "--verbose", action="count", default=0,
                           help="more log output (-vv for debug)")
    verbosity.add_argument("-q", "--quiet", action="store_true",
                           help="only errors; no progress bars")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(module_name)
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_args(p)
        p.set_defaults(_run=module.run)
    return parser


def _configure_logging(verbose: int, quiet: bool) -> logging.Handler:
    level = logging.ERROR if quiet else (logging.WARNING, logging.INFO, logging.DEBUG)[
        min(verbose, 2)]
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    logger = logging.getLogger("parafsi")
    logger.addHandler(handler)
    logger.setLevel(level)
    return handler


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one ``warning: <message>`` line on stderr (no source line)."""
    print(f"warning: {message}", file=sys.stderr if file is None else file)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``parafsi`` with ``argv`` (default: ``sys.argv[1:]``); return the exit code.

    A :class:`~parafsi.ParafsiError` becomes one line ``error: <message>`` on stderr and exit
    code 2 (so do a ``MemoryError``, an undecodable input file and an empty ``-o``); Ctrl-C
    becomes one ``error:`` line and exit code 130; any other exception keeps its traceback.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments without the program name, e.g. ``["mesh", "case.toml"]``;
        default: ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit code: 0 on success, 2 for a :class:`~parafsi.ParafsiError`, otherwise the
        command's own code. Invalid arguments exit through argparse (``SystemExit``).
    """
    parser = _build_parser()
    args = parser.parse_args(argv)
    for name in _OUTPUT_OPTIONS:
        value = getattr(args, name, None)
        if value is not None and not str(value).strip():
            print(f"error: -o/--{name.replace('_', '-')} must name a folder; got an empty "
                  "string.", file=sys.stderr)
            return 2
    handler = _configure_logging(args.verbose, args.quiet)
    try:
        with warnings.catch_warnings():  # restores showwarning and the filters on exit
            warnings.showwarning = _show_warning
            return int(args._run(args) or 0)
    except ParafsiError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"error: parafsi {args.command} interrupted (Ctrl-C); files already written "
              "are complete, the one being written was discarded.", file=sys.stderr)
        return 130
    except MemoryError:
        print(f"error: parafsi {args.command} ran out of memory; reduce the problem size "
              "(mesh element size, samples, grid steps).", file=sys.stderr)
        return 2
    except UnicodeDecodeError as err:
        print(f"error: an input file is not UTF-8 text ({err.reason} at byte offset "
              f"{err.start}); save it as UTF-8.", file=sys.stderr)
        return 2
    finally:
        logger = logging.getLogger("parafsi")
        logger.removeHandler(handler)
        logger.setLevel(logging.NOTSET)
