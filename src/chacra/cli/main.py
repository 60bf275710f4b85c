"""``chacra``: the command line. Thin: it parses arguments, calls the app layer and maps errors to exit codes.

Exit codes: 0 success, 1 a valid input that fails (an invalid mechanism, an
infeasible design), 2 invalid input or usage, 3 an internal error (a bug:
``error: internal error in STEP: TYPE; please report``). User errors print one
line and never a traceback; ``CHACRA_DEBUG=1`` shows the traceback of an
internal error.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import sys
from pathlib import Path

from chacra.cli import analyze as analyze_command
from chacra.cli import export as export_command
from chacra.cli import serve as serve_command
from chacra.errors import ChacraError, DegreesOfFreedomError, FormatError, LockError, OpenJointsError
from chacra.limits import MAX_SEED, MAX_STEPS
from chacra.cli.printing import print_design
from chacra.cli.values import number, whole
from chacra.cli.hardware import add_hardware_options, fill_hardware, hardware_from_arguments
from chacra.options import DESIGN_DEFAULTS, check_together, flag, option

__all__ = ["main", "build_parser"]

EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # exit 2, as for every invalid input
        # a value out of its range is told in one line, as every other invalid input; a command line that does
        # not parse (a missing or unknown argument) shows the usage above it
        if not re.match(r"argument [-\w/]+: (must be|expected) ", message):
            self.print_usage(sys.stderr)
        self.exit(EXIT_INVALID, f"error: {message}\n")


def _positive(text: str) -> int:
    value = whole(text)
    if value < 1:
        raise argparse.ArgumentTypeError("must be a whole number of at least 1")
    return value


def _steps(text: str) -> int:
    """Motor steps: a whole number from 1 to ``MAX_STEPS`` (chacra.limits)."""
    value = whole(text)
    if not 1 <= value <= MAX_STEPS:
        raise argparse.ArgumentTypeError(f"must be a whole number from 1 to {MAX_STEPS:,}, got {value}")
    return value


def _seed(text: str) -> int:
    """A sampling seed: a whole number from 0 to ``MAX_SEED`` (chacra.limits)."""
    value = whole(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be a whole number from 0 to {MAX_SEED}, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="chacra", description="Design moving planar characters driven by one motor.")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True

    simulate = commands.add_parser("simulate", help="simulate one motor revolution and write its animation")
    simulate.add_argument("mechanism", help="a .mechanism.json file")
    simulate.add_argument("--steps", type=_steps, default=360, help="motor steps per revolution (default 360)")
    simulate.add_argument("-o", "--output", required=True,
                          help="output prefix: writes OUT.motion.json, OUT.svg, OUT.gif and OUT.mp4")

    verify = commands.add_parser("verify", help="check that a mechanism is valid and report its margins")
    verify.add_argument("mechanism", help="a .mechanism.json file")
    verify.add_argument("--character", help="the .chacra.json file it was built for")
    verify.add_argument("--steps", type=_steps, default=360, help="motor steps per revolution (default 360)")
    verify.add_argument("--out-of-phase", action="append", default=[], metavar="LIMB",
                        help="a limb the mechanism runs half a turn out of phase (as given to design; default the "
                             "limbs the file names)")
    verify.add_argument("--dynamics", action="store_true",
                        help="also drive it in a physics engine (MuJoCo) and check it still reaches pose B")
    verify.add_argument("--allow-unbuildable", action="store_true",
                        help="pass a file with layers whose parts fail the fabrication check (the problems are "
                             "still listed)")
    add_hardware_options(verify, "the pins and plates the file's parts are checked for (as given to design)",
                         recorded=True)

    design = commands.add_parser("design", help="build the mechanism that moves a character between its poses")
    design.add_argument("character", help="a .chacra.json file")
    design.add_argument("-o", "--output", required=True, help="the .mechanism.json file to write")
    design.add_argument("--alpha", type=number, default=DESIGN_DEFAULTS.alpha,
                        help=f"safety angle each rocker is tried with first, degrees (default {DESIGN_DEFAULTS.alpha:g}; "
                             f"the paper found 20 to 50 good)")
    design.add_argument("--seed", type=_seed, default=0, help="sampling seed (default 0): same seed, same mechanism")
    design.add_argument("--min-transmission", type=number, default=DESIGN_DEFAULTS.min_transmission,
                        help="smallest transmission angle allowed anywhere in the cycle, degrees "
                             f"(default {DESIGN_DEFAULTS.min_transmission:g})")
    design.add_argument("--out-of-phase", action="append", default=[], metavar="LIMB",
                        help="a part joined to the root whose limb runs half a turn out of phase: it starts in "
                             "pose b and is in pose a when the others reach pose b (repeat for several)")
    design.add_argument("--max-torque", type=number, metavar="NMM",
                        help="the motor's torque in N*mm: keep the best of several candidates that needs at most "
                             "this at its peak (lower torque, smaller play), or fail naming the costliest connection")
    design.add_argument("--no-fabricate", action="store_true",
                        help="write the bare mechanism: no layers and no physical outlines for the added parts")
    design.add_argument("--alpha-min", type=number, default=DESIGN_DEFAULTS.alpha_min,
                        help=f"smallest safety angle a rocker may be given, degrees (default {DESIGN_DEFAULTS.alpha_min:g})")
    design.add_argument("--alpha-max", type=number, default=DESIGN_DEFAULTS.alpha_max,
                        help=f"largest safety angle a rocker may be given, degrees (default {DESIGN_DEFAULTS.alpha_max:g})")
    add_hardware_options(design, "every part keeps its holes a hole and a wall apart")
    design.add_argument("--no-levers", action="store_true",
                        help="never carry an attachment point beyond a part's outline on a tab (a lever)")
    design.add_argument("--allow-unbuildable", action="store_true",
                        help="when no design keeps every part's holes far enough apart, write the best one anyway "
                             "and list the problems")

    examples = commands.add_parser("examples", help="list the built-in characters, or write one")
    examples.add_argument("name", nargs="?", help="the example to write")
    examples.add_argument("-o", "--output", help="where to write it (default NAME.chacra.json, which is never "
                                                 "replaced without --force: it may hold your edits)")
    examples.add_argument("--force", action="store_true", help="replace NAME.chacra.json when it is there already")

    schema = commands.add_parser("schema", help="print the JSON Schema of a file format")
    schema.add_argument("kind", choices=["character", "mechanism", "motion"])

    check = commands.add_parser("validate", help="check that a file follows the chacra formats")
    check.add_argument("file")

    demo = commands.add_parser("demo", help="run the main job on a built-in example")
    demo.add_argument("-o", "--output", default="chacra-demo", help="output folder (default chacra-demo)")
    demo.add_argument("--no-serve", action="store_true",
                      help="stop after writing the files (do not start the designer; for scripts and CI)")
    demo.add_argument("--no-browser", action="store_true", help="start the designer without opening the browser")

    # commands that live in their own modules: each adds its parser and runs its arguments
    for module in _MODULE_COMMANDS.values():
        module.add_parser(commands)
    return parser


def _simulate(arguments) -> int:
    from chacra.app import simulate_to_files

    # each file is said as it is written: the GIF and the MP4 take many seconds each
    outputs = simulate_to_files(arguments.mechanism, arguments.output, steps=arguments.steps,
                                written=lambda path: print(f"wrote {path}", flush=True))
    if outputs.mp4 is None:
        print("note: no ffmpeg available, so no .mp4 was written")
    for finding in outputs.findings:  # the motion was written, but a real build would not run smoothly
        what = {"singular": "singular configuration", "branch": "jump to another assembly branch"}.get(
            finding.kind, finding.kind)
        print(f"warning: {what} at motor angle {finding.motor_deg:.2f} degrees "
              f"({', '.join(finding.bodies)}); run chacra verify for the report", file=sys.stderr)
    return EXIT_OK


def _verify(arguments) -> int:
    from chacra.app.export import check_mechanism
    from chacra.analysis.dynamics import require_mujoco
    from chacra.app.jobs import unrelated_character, verify_dynamics_mechanism, verify_mechanism
    from chacra.fabrication.settings import FabricationSettings
    from chacra.formats.files import load_character, load_mechanism

    if arguments.out_of_phase and arguments.character is None:
        raise FormatError("--out-of-phase", "", "needs --character: the limbs out of phase are checked against the "
                                                "character's poses")
    mechanism = load_mechanism(arguments.mechanism)  # each file read once
    character = load_character(arguments.character) if arguments.character is not None else None
    if character is not None and (mixed_up := unrelated_character(mechanism, character)) is not None:
        raise FormatError(arguments.character, "", f"not the character of {arguments.mechanism}: {mixed_up}")
    fill_hardware(arguments, mechanism.hardware)
    hardware = hardware_from_arguments(arguments)  # checked before the work, like design's
    if arguments.dynamics:
        require_mujoco()  # before the report, not after it
    report = verify_mechanism(mechanism, character, steps=arguments.steps, out_of_phase=arguments.out_of_phase)
    print(report.describe(Path(arguments.mechanism).name))
    ok = report.ok
    if character is not None and any(p.startswith("pose B is not reached") for p in report.problems):
        # the likeliest cause: the character was posed again after its design
        print(f"{Path(arguments.mechanism).name}: if {arguments.character} was changed after the design, design it "
              f"again (chacra design {arguments.character} -o {arguments.mechanism})")
    if ok:  # a file with layers is meant to be cut: its parts must pass the fabrication check too
        check = check_mechanism(mechanism, FabricationSettings.from_hardware(hardware))
        if check is not None:
            print(check.describe())
            ok = check.ok or arguments.allow_unbuildable
            if not check.ok:  # the first line speaks of the motion only: say what the exit code means
                print(f"{Path(arguments.mechanism).name}: moves as designed, but its parts cannot be cut and "
                      "assembled as laid out (the problems above)")
    if arguments.dynamics and ok:
        dynamics = verify_dynamics_mechanism(mechanism, character, arguments.out_of_phase)
        print(dynamics.describe())
        ok = dynamics.ok
    return EXIT_OK if ok else EXIT_FAILED


def _design(arguments) -> int:
    from chacra.app.design import design_file

    # the designer's Build options check the same table with the same words (chacra.options)
    chosen = {key: getattr(arguments, key) for key in ("alpha", "alpha_min", "alpha_max", "min_transmission")}
    for key, value in chosen.items():
        option(key).check(value, flag(key), "")
    check_together(chosen, "--")
    if arguments.max_torque is not None:  # steered by the motor's torque (chacra.app.steering)
        return analyze_command.design_within_torque(arguments)
    hardware = hardware_from_arguments(arguments)
    report, check = design_file(arguments.character, arguments.output, alpha=arguments.alpha, seed=arguments.seed,
                                min_transmission=arguments.min_transmission, out_of_phase=arguments.out_of_phase,
                                fabricate=not arguments.no_fabricate, hardware=hardware,
                                alpha_min=arguments.alpha_min, alpha_max=arguments.alpha_max,
                                levers=not arguments.no_levers, allow_unbuildable=arguments.allow_unbuildable)
    print_design(report, check, analyze_command.motor_line(arguments.output, hardware), arguments.output)
    return EXIT_OK


def _examples(arguments) -> int:
    from chacra.examples import example, example_names

    names = example_names()
    if arguments.name is None:
        for name in names:
            character = example(name)
            print(f"{name:14s} {character.name}: {len(character.components)} parts")
        return EXIT_OK
    wanted = _example_name(arguments.name)
    if wanted not in names:
        raise FormatError(arguments.name, "", f"no such example; choose one of {', '.join(names)}")
    output = arguments.output or f"{wanted}.chacra.json"
    if arguments.output is None and os.path.lexists(output) and not arguments.force:
        raise FormatError(output, "", "is there already (your edits, maybe): give -o to write the example elsewhere, "
                                      "or --force to replace it")
    Path(output).parent.mkdir(parents=True, exist_ok=True)  # as design and simulate do
    example(wanted).save(output)
    print(f"wrote {output}")
    return EXIT_OK


def _example_name(name: str) -> str:
    """The listing shows both the id and the name ("dragon-neck Dragon neck"): either is taken, in any case."""
    return name.strip().lower().replace(" ", "-").replace("_", "-")


def _schema(arguments) -> int:
    import json

    from chacra.formats import schema

    print(json.dumps(schema(arguments.kind), indent=1))
    return EXIT_OK


def _validate(arguments) -> int:
    # every format chacra writes is checked here, the motion files of ``chacra simulate`` too
    from chacra.formats import load_any

    document = load_any(arguments.file)
    print(f"{arguments.file}: a valid {type(document).__name__.lower()} file")
    return EXIT_OK


def _demo(arguments) -> int:
    from chacra.app.demo import demo_character_path, run_demo

    folder = Path(arguments.output)
    for line in run_demo(folder):
        print(line)
    if arguments.no_serve:
        return EXIT_OK
    # the main job ends in the designer, on the character it just built, saving into the demo folder
    print(f"starting the designer on {demo_character_path(folder)}", flush=True)
    return serve_command.serve(demo_character_path(folder), projects=folder, open_browser=not arguments.no_browser)


_MODULE_COMMANDS = {"export": export_command, "serve": serve_command, "analyze": analyze_command}

_COMMANDS = {"simulate": _simulate, "verify": _verify, "design": _design, "examples": _examples, "schema": _schema, "validate": _validate, "demo": _demo}


#: Which input and output files of each command must differ (an output over its input would lose it).
def _outputs(arguments) -> list[str]:
    if arguments.command == "design" or (arguments.command == "examples" and arguments.output):
        return [arguments.output]
    if arguments.command == "simulate":
        return [arguments.output + suffix for suffix in (".motion.json", ".svg", ".gif", ".mp4")]
    return []


def _inputs(arguments) -> list[str]:
    names = [getattr(arguments, key, None) for key in ("character", "mechanism", "file")]
    return [name for name in names if name]


def _same_file(first: str, second: str) -> bool:
    try:
        return os.path.samefile(first, second)
    except (OSError, ValueError):
        try:
            return Path(first).resolve() == Path(second).resolve()
        except (OSError, ValueError, RuntimeError):
            return False


def _stem(path: str) -> str:
    """A file's name without its folder and its chacra suffixes: ``ballerina`` for ``in/ballerina.chacra.json``."""
    name = Path(path).name.removesuffix(".json")
    for suffix in (".chacra", ".character", ".mechanism"):
        name = name.removesuffix(suffix)
    return name


def _into_folder(arguments) -> None:
    """A file's ``-o`` that names a folder (one that exists, or any name ending in a slash) gets the file's
    usual name in that folder, as ``cp`` does: ``design ballerina.chacra.json -o out/`` writes
    ``out/ballerina.mechanism.json``, ``simulate m.mechanism.json -o out`` writes ``out/m.motion.json`` and the
    rest; a folder ending in a slash that does not exist yet is made."""
    output = getattr(arguments, "output", None)
    if arguments.command not in ("design", "examples", "simulate") or not output or not output.strip():
        return
    slash = output.endswith(("/", os.sep))
    if not (slash or os.path.isdir(output)):
        return
    if arguments.command == "design":
        name = f"{_stem(arguments.character)}.mechanism.json"
    elif arguments.command == "simulate":  # -o is the prefix of its files
        name = _stem(arguments.mechanism)
    elif arguments.name is not None:
        name = f"{_example_name(arguments.name)}.chacra.json"
    else:
        return  # listing the examples writes nothing
    blocked = _not_a_folder(output)
    if blocked is not None:
        raise FormatError(output, "", f"cannot be the folder to write into: {blocked}; choose another -o")
    os.makedirs(output, exist_ok=True)
    arguments.output = os.path.join(output, name)


def _check_files(arguments) -> None:
    """Refuse a missing input, an empty output name, and an output that would replace an input file."""
    output = getattr(arguments, "output", None)
    if output is not None and not output.strip():
        raise FormatError("-o", "", "the output name is empty")
    for read in _inputs(arguments):  # before the heavy imports: a mistyped name is told at once
        if not os.path.lexists(read):
            raise FormatError(read, "", "no such file")  # the readers' words (chacra.formats.files)
    _into_folder(arguments)
    for written in _outputs(arguments):
        blocked = _not_a_folder(os.path.dirname(written) or ".")  # a missing folder is made when the file is written
        if blocked is not None:
            raise FormatError(written, "", f"cannot be written: {blocked.replace('it is', 'its folder is')}; "
                                           "choose another -o")
        for read in _inputs(arguments):
            if _same_file(written, read):
                raise FormatError(written, "", f"the output would replace the input file {read}; "
                                               "choose another -o")
    if arguments.command == "export":  # -o is the folder the files go into
        blocked = _not_a_folder(arguments.output)
        if blocked is not None:
            raise FormatError(arguments.output, "", f"cannot be the folder to write into: {blocked}; choose "
                                                    "another -o")


def _not_a_folder(path: str) -> str | None:
    """Why ``path`` cannot be (or become) a folder: it, or the nearest part of it that exists, is a file."""
    place = Path(path)
    while not place.exists() and place != place.parent:
        place = place.parent
    if place.exists() and not place.is_dir():
        return "it is a file" if str(place) == str(Path(path)) else f"{place} is a file"
    return None


def _next_step(error: FormatError) -> str:
    """What to do with a file of the other kind: a character is designed first, a mechanism is already designed."""
    from chacra.formats.documents import CHARACTER_FORMAT, MECHANISM_FORMAT

    if error.path != "format":
        return ""
    if error.reason == f"expected '{MECHANISM_FORMAT}', got '{CHARACTER_FORMAT}'":
        stem = error.source.removesuffix(".json").removesuffix(".chacra").removesuffix(".mechanism")
        written = f"{stem}.mechanism.json" if f"{stem}.mechanism.json" != error.source else f"{stem}.designed.json"
        return f"; it is a character: design it first (chacra design {error.source} -o {written})"
    if error.reason == f"expected '{CHARACTER_FORMAT}', got '{MECHANISM_FORMAT}'":
        return "; it is a mechanism, already designed: export, verify, simulate or analyze it"
    return ""


def _internal(error: BaseException, command: str) -> str:
    """``internal error in STEP: TYPE; please report``, STEP the command and the module that failed."""
    module = None
    trace = error.__traceback__
    while trace is not None:  # the innermost frame of chacra's own code
        name = trace.tb_frame.f_globals.get("__name__", "")
        if name.startswith("chacra.") and not name.startswith("chacra.cli"):
            module = name.removeprefix("chacra.")
        trace = trace.tb_next
    step = f"{command} ({module})" if module else command
    return f"internal error in {step}: {type(error).__name__}; please report"


def _silence_stdout() -> None:
    """Point standard output at the null device: Python's flush at exit would meet the broken pipe again."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    for stream in (sys.stdout, sys.stderr):  # a name that is not UTF-8 is shown escaped, not fatal
        with contextlib.suppress(AttributeError, ValueError, TypeError):
            stream.reconfigure(errors="backslashreplace")
    command, arguments = "chacra", None
    try:
        arguments = build_parser().parse_args(argv)
        command = arguments.command
        from threadpoolctl import threadpool_limits

        threadpool_limits(1, user_api="blas")  # this process is ours: small matrices, one thread (chacra.threads)
        _check_files(arguments)
        if arguments.command in _MODULE_COMMANDS:
            return _MODULE_COMMANDS[arguments.command].run(arguments)
        return _COMMANDS[arguments.command](arguments)
    except FormatError as error:
        print(f"error: {error}{_next_step(error)}", file=sys.stderr)
        return EXIT_INVALID
    except (LockError, OpenJointsError, DegreesOfFreedomError) as error:  # a mechanism file that cannot move
        # (changed by hand, as a rule): name it, and what tells the rest
        source = getattr(arguments, "mechanism", None) if arguments is not None else None
        if source is None:
            print(f"error: {error}", file=sys.stderr)
        else:
            name = Path(source).name
            hint = f"; chacra verify {name} lists what is wrong with it" if command != "verify" else ""
            print(f"error: {name}: {error}{hint}", file=sys.stderr)
        return EXIT_FAILED
    except ChacraError as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (chacra ... | head): nothing to report to it
        _silence_stdout()
        return EXIT_FAILED
    except OSError as error:
        if os.environ.get("CHACRA_DEBUG"):
            raise
        name = f"{error.filename}: " if error.filename else ""
        print(f"error: {name}{error.strerror or error}", file=sys.stderr)
        return EXIT_FAILED
    except Exception as error:  # a bug: one line to report, the traceback with CHACRA_DEBUG
        if os.environ.get("CHACRA_DEBUG"):
            raise
        print(f"error: {_internal(error, command)}", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
