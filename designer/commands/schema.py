"""``kick-designer schema``: print the JSON Schema of kick files."""

from __future__ import annotations

import argparse
import json

from ..kick.io import kick_schema

NAME = "schema"
HELP = "print the JSON Schema of kick files (a copy is kept at kicks/kick.schema.json)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    del p


def schema_text() -> str:
    return json.dumps(kick_schema(), indent=2) + "\n"


def run(args: argparse.Namespace) -> int:
    print(schema_text(), end="")
    return 0
