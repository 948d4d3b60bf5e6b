"""Command-line interface: a thin shell over the public API.

Each sub-command lives in its own module of this package exposing
``add_arguments(parser)`` and ``execute(args) -> int``; modules are imported
only when their command runs, so ``trainbridge --help`` starts fast.

Bad input of any kind ends with one line on stderr naming the field and the
reason, and exit status 2 (never a traceback).
"""

from __future__ import annotations

import argparse
import importlib
import sys

COMMANDS = {
    "run": ("trainbridge.cli.run", "passage or speed sweep of the trains in a case file"),
    "check": ("trainbridge.cli.check", "Eurocode dynamic check of a deck (EN 1991-2, EN 1990 A2)"),
    "dimensionless": (
        "trainbridge.cli.dimensionless",
        "minimum normalized contact force of the dimensionless SIM (paper §3)",
    ),
    "fatigue": (
        "trainbridge.cli.fatigue",
        "fatigue damage of the bending stress under a traffic of trains (EN 1993-1-9, rainflow, Miner)",
    ),
    "study": ("trainbridge.cli.study", "parametric studies: run, resume, export"),
    "reproduce": ("trainbridge.cli.reproduce", "regenerate the paper's figures and tables"),
    "trains": ("trainbridge.cli.trains", "the built-in trains: axles, length, load and source"),
    "serve": ("trainbridge.cli.serve", "the local web app: build a case, run it, see the results"),
}


class _Parser(argparse.ArgumentParser):
    """argparse with the one-line refusal of every other bad input (no usage block)."""

    def error(self, message):
        if message.startswith("argument ") and ": " in message:
            message = message[len("argument "):]  # "--maintenance: invalid choice: ..."
        self.exit(2, f"trainbridge: error: {message} (see trainbridge {self.prog.split(None, 1)[-1]} --help)\n"
                  if self.prog != "trainbridge" else f"trainbridge: error: {message}\n")


def _parser(command: str | None) -> argparse.ArgumentParser:
    parser = _Parser(
        prog="trainbridge",
        description="Dynamic analysis of high-speed railway bridges under train passage.",
    )
    parser.add_argument("--version", action="version", version=f"trainbridge {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=help_)
        if name == command:  # import only the module of the command being run
            importlib.import_module(module).add_arguments(p)
    return parser


def _version() -> str:
    from ..version import version

    return version()


def main(argv=None) -> int:
    """Entry point of the ``trainbridge`` console script."""
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if a in COMMANDS), None)
    parser = _parser(command)
    args = parser.parse_args(argv)  # argparse exits with status 2 on bad usage
    if args.command is None:
        parser.print_help()
        return 2
    import warnings

    from ..errors import InputError

    with warnings.catch_warnings(record=True) as caught:  # held until the command's end
        warnings.simplefilter("default")
        try:
            status = int(importlib.import_module(COMMANDS[args.command][0]).execute(args) or 0)
        except InputError as exc:  # the one line is the only line: its warnings are dropped
            print(f"trainbridge: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("trainbridge: interrupted", file=sys.stderr)
            return 130
    for w in caught:  # a command that ran: its warnings, as they would have been shown
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
