"""``wmm export-urdf``: write the robot's URDF for given parameters."""

from __future__ import annotations

import argparse
import sys

from wmm.description.parameters import Parameters
from wmm.description.render import export_urdf, render_urdf


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export-urdf`` subcommand."""
    parser = subparsers.add_parser(
        "export-urdf",
        help="write the robot's URDF (to stdout, or a file)",
        description="Render robot_description/urdf/wmm.urdf.xacro to URDF with checked parameters.",
    )
    parser.add_argument("-o", "--output", help="file to write (default: standard output)")
    add_set_argument(parser)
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
    if args.output:
        path = export_urdf(args.output, params)
        print(f"wrote {path}", file=sys.stderr)
    else:
        sys.stdout.write(render_urdf(params))
    return 0
