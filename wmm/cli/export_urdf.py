"""``wmm export-urdf``: write the robot's URDF for given parameters, the thesis's arm or another."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmm._atomic import write_text_atomic
from wmm.cli._arm import add_arm_arguments, arm_mount
from wmm.description.parameters import Parameters
from wmm.description.render import export_urdf, render_urdf
from wmm.exceptions import DescriptionError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export-urdf`` subcommand."""
    parser = subparsers.add_parser(
        "export-urdf",
        help="write the robot's URDF (to stdout, or a file)",
        description="Render robot_description/urdf/wmm.urdf.xacro to URDF with checked parameters; "
        "with --arm, the platform with that arm mounted on it (validated and loaded before it is written).",
    )
    parser.add_argument("-o", "--output", help="file to write (default: standard output)")
    add_set_argument(parser)
    add_arm_arguments(parser)
    parser.set_defaults(handler=run)


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--set NAME=VALUE`` option shared by commands that build the robot."""
    parser.add_argument(
        "--set",
        dest="assignments",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a description parameter, SI units (angles also as e.g. 45deg); repeatable",
    )


def run(args: argparse.Namespace) -> int:
    """Render and write the URDF."""
    params = Parameters.from_assignments(args.assignments)
    mount = arm_mount(args)
    if mount is not None:
        from wmm.robot.model import load_robot

        text = load_robot(params, arm=mount).urdf  # validated, loaded and its start solved
        if args.output:
            target = Path(args.output)
            try:
                write_text_atomic(target, text)
            except OSError as error:
                raise DescriptionError(f"cannot write {target}: {error}", element=str(target)) from None
            print(f"wrote {target}", file=sys.stderr)
        else:
            sys.stdout.write(text)
        return 0
    if args.output:
        path = export_urdf(args.output, params)
        print(f"wrote {path}", file=sys.stderr)
    else:
        sys.stdout.write(render_urdf(params))
    return 0
