"""The `hopper` command group, its sub-groups and the one place where errors become exit status 2.

Physics lives in the package; the command modules only parse options, call the API and format.
"""
import contextlib
import json
import math
import os
import signal
import sys
import threading
import warnings
from typing import Any

import click

from hopper.errors import HopperError, NonFiniteResult
from hopper.units import annotate

EXIT_INTERNAL = 1  #: a bug in hopper, not the user's input
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130  #: the shell's convention for a command stopped by Ctrl-C (128 + SIGINT)


class _Interrupt(BaseException):
    """Ctrl-C, carried past click's own handler (which prints a blank line to stderr before its Abort)."""


def is_interrupt(exc: BaseException) -> bool:
    """Whether `exc` is Ctrl-C: a KeyboardInterrupt, or the SystemError numba's dispatcher raises when the
    KeyboardInterrupt of a signal arrives while it converts a compiled function's result (a chain of SystemErrors,
    each caused by the next, ending in the KeyboardInterrupt)."""
    while isinstance(exc, SystemError):
        exc = exc.__cause__
    return isinstance(exc, KeyboardInterrupt)


@contextlib.contextmanager
def _carry_interrupt():
    try:
        yield
    except (KeyboardInterrupt, SystemError) as exc:
        if not is_interrupt(exc):
            raise
        raise _Interrupt() from exc


def interrupted(message: str = "") -> None:
    """The one way a command ends on Ctrl-C: a second Ctrl-C ignored, one stderr line `hopper: interrupted`
    (with `message` after it), exit status 130."""
    if threading.current_thread() is threading.main_thread():  # signal.signal works there only
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    click.echo(f"hopper: interrupted{message}", err=True)
    sys.exit(EXIT_INTERRUPTED)


class HopperCommand(click.Command):
    """A command that refuses --markdown with --json (each prints the whole result its own way)."""

    def invoke(self, ctx):  # noqa: D102
        if ctx.params.get("markdown") and ctx.params.get("as_json"):
            raise click.UsageError("--markdown and --json: one of them at a time")
        return super().invoke(ctx)


class CommandGroup(click.Group):
    """A group of hopper's commands (`hopper bench`, `hopper chart`): each is a HopperCommand."""

    command_class = HopperCommand


class HopperGroup(click.Group):
    """A click group that turns every user error into one line on stderr and exit status 2, and Ctrl-C anywhere
    into one line `hopper: interrupted` and exit status 130."""

    command_class = HopperCommand
    group_class = CommandGroup

    def make_context(self, *args, **kwargs):  # noqa: D102
        with _carry_interrupt():
            return super().make_context(*args, **kwargs)

    def invoke(self, ctx):  # noqa: D102
        with _carry_interrupt():
            return super().invoke(ctx)

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):  # noqa: D102
        # numpy's overflow warnings would be a second stderr line: every result is checked for non-finite values
        # before it is printed (emit), which is where such a failure is reported
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.exceptions.Exit as exc:
            sys.exit(exc.exit_code)
        except click.exceptions.NoArgsIsHelpError as exc:  # `hopper`, `hopper chart`, ...: the help, as --help
            click.echo(exc.ctx.get_help())
            sys.exit(0)
        except (click.exceptions.Abort, KeyboardInterrupt, _Interrupt):
            interrupted()
        except click.ClickException as exc:
            click.echo(f"hopper: error: {_one_line(exc.format_message())}", err=True)
            sys.exit(EXIT_USAGE)
        except HopperError as exc:
            click.echo(f"hopper: error: {_one_line(str(exc))}", err=True)
            sys.exit(EXIT_USAGE)
        except Exception as exc:  # a bug: still one line (HOPPER_DEBUG=1 shows the traceback)
            if is_interrupt(exc):
                interrupted()
            if os.environ.get("HOPPER_DEBUG"):
                raise
            click.echo(f"hopper: internal error: {type(exc).__name__}: {_one_line(str(exc))} (a bug in hopper: "
                       "please report it with the command; HOPPER_DEBUG=1 shows where)", err=True)
            sys.exit(EXIT_INTERNAL)
        if not standalone_mode:
            return rv
        sys.exit(rv if isinstance(rv, int) else 0)


def _one_line(message: str) -> str:
    return " ".join(message.split())


def _print_version(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    """--version: click's version line, with hopper.__version__ read only when asked for (importlib.metadata)."""
    if value and not ctx.resilient_parsing:
        from hopper import __version__

        click.echo(f"hopper, version {__version__}")
        ctx.exit()


@click.group(cls=HopperGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--version", is_flag=True, expose_value=False, is_eager=True, callback=_print_version,
              help="Show the version and exit.")
def main() -> None:
    """Hopper and silo design: radial stress fields, mass-flow limits, discharge, wall loads, DEM.

    Angles in degrees, lengths in metres, densities in kg/m³, stresses in kPa (units in brackets in every
    help text). phi is the effective angle of internal friction, phi_w the wall friction angle, the
    half-angle is measured from the vertical. Every command that prints a result takes --json; the
    file a result goes to is -o/--output (side files have named options: --report, --checkpoint, ...).
    Exit status: 0 done, 2 bad input or no answer (one line on stderr saying why), 3 a DEM run that measured
    no discharge rate, 130 interrupted, 1 a bug in hopper.
    """


@main.group(cls=CommandGroup)
def bench() -> None:
    """Speed against error: work-precision tables for the solvers."""


@main.group(cls=CommandGroup)
def chart() -> None:
    """Design charts written to an image file (PNG by default, SVG/PDF by extension)."""


def _jsonable(value: Any, where: str = "") -> Any:
    """Plain JSON types; a non-finite number is a failure that must not pass as a value (HopperError naming it)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise NonFiniteResult(f"the result {where or 'value'} is {value!r}: the computation overflowed or failed "
                              "for these inputs")
    if isinstance(value, dict):
        return {k: _jsonable(v, k) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, where) for v in value]
    if hasattr(value, "tolist"):
        return _jsonable(value.tolist(), where)
    return value


def out(text: str) -> None:
    """Print to standard output; a full disk or a closed device is a one-line error, not a traceback."""
    try:
        click.echo(text)
        sys.stdout.flush()
    except BrokenPipeError:  # the reader went away (e.g. `| head`): nothing more to say
        sys.stderr.close()
        sys.exit(0)
    except OSError as exc:
        raise HopperError(f"cannot write to standard output: {exc.strerror or exc}") from None


def emit(data: dict, as_json: bool, text: str, plane: bool = False, units: dict | None = None) -> None:
    """Print `text` for people, or `data` as JSON for machines, with its `units` map and the tool's `version`
    (hopper.units). plane: the result is per metre of depth (wedge, 2D DEM); units: units that depend on the result.
    A non-finite number anywhere in `data` is refused (NonFiniteResult) before anything is printed.
    """
    checked = document(data, plane, units)  # checked for the text too: it shows the same numbers
    out(json.dumps(checked, indent=2, ensure_ascii=False) if as_json else text)


def document(data: dict, plane: bool = False, units: dict | None = None) -> dict:
    """`data` with its `units` map and `version` as plain JSON types; NonFiniteResult for a non-finite number (so a
    command can check a result before it writes a file from it, not only before it prints it)."""
    return _jsonable(annotate(data, plane, units))
