"""Command-line options shared by the commands, defined once."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer


class Format(str, Enum):
    table = "table"
    csv = "csv"
    json = "json"


SpecArg = Annotated[Path, typer.Argument(metavar="ROBOT.yaml", help="Robot spec (YAML), or a URDF file (.urdf).", show_default=False)]
FormatOpt = Annotated[Format, typer.Option("--format", "-f", help="Output on stdout: rich tables, CSV or JSON.")]
CsvOpt = Annotated[
    Optional[Path], typer.Option("--csv", help="Also write the results as CSV to this file (atomically).")
]
DigitsOpt = Annotated[
    Optional[int],
    typer.Option(
        "--digits",
        min=0,
        max=17,
        help="Decimals shown: tables default to 4; CSV and JSON are in full precision unless given.",
    ),
]
StrictOpt = Annotated[
    bool, typer.Option("--strict", help="Treat physically suspicious links (triangle inequality) as errors.")
]
StateOpt = Annotated[
    Optional[list[str]], typer.Option("--state", "-s", help="Evaluate only this state (repeatable).")
]
AbsOpt = Annotated[
    Optional[float], typer.Option("--abs", min=0, help="Absolute tolerance (overrides the spec's).", show_default=False)
]
RelOpt = Annotated[
    Optional[float], typer.Option("--rel", min=0, help="Relative tolerance (overrides the spec's).", show_default=False)
]

TipOpt = Annotated[
    Optional[str],
    typer.Option(
        "--tip", metavar="LINK", show_default=False,
        help="URDF only: use the chain from the root link to this link (needed when the robot branches).",
    ),
]
