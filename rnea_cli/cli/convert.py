"""``rnea convert``: a URDF (or a DH spec) as the equivalent YAML spec with explicit joint frames."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import SpecError
from . import command_set, fail
from .options import StrictOpt, TipOpt

commands = command_set()

RobotArg = Annotated[
    Path,
    typer.Argument(metavar="ROBOT.urdf|ROBOT.yaml", help="A URDF file, or a robot spec (YAML).", show_default=False),
]
OutputOpt = Annotated[
    Optional[Path],
    typer.Option("--output", "-o", help="Write the spec to this file (atomically) instead of stdout.", show_default=False),
]


@commands.command()
def convert(robot_path: RobotArg, output: OutputOpt = None, tip: TipOpt = None, strict: StrictOpt = False) -> None:
    """Write the robot as a spec with explicit joint frames (convention: frames), giving the same torques.

    From a URDF: its serial chain (to --tip), fixed joints merged, source naming the file. From a DH
    spec: each joint placed by origin and axis, states and everything else kept."""
    from ..atomic import write_atomic
    from ..urdf import convert as to_frames

    try:
        text, spec = to_frames(robot_path, tip=tip, strict=strict)
        for warning in spec.warnings:
            typer.echo(str(warning), err=True)
        if output is not None:
            write_atomic(output, text)
    except SpecError as error:
        fail(error)
    if output is None:
        sys.stdout.write(text)
    else:
        joints = spec.robot.joint_names
        typer.echo(f"wrote {output}: {len(joints)} joint{'s' if len(joints) != 1 else ''} ({', '.join(joints)})", err=True)
