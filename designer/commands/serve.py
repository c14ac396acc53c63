"""``kick-designer serve [--host H] [--port P] [--viser-port V] [--kicks DIR] [--token T]
[--plain-lighting]``.

One process: the HTTP API and landing page (FastAPI on ``--port``, default 8000) and the viser
3D editor (``--viser-port``, default 8080), with darwin_op's front kick open. Loopback only
unless ``--host`` says otherwise; on any other host both require an access token (``--token``,
or one generated and printed in the URLs).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from server.app import Designer

NAME = "serve"
HELP = "start the web kick designer (HTTP API + landing page, and the viser 3D editor)"
DEFAULT_KICK = "front_right"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to bind (default 127.0.0.1, loopback only; 0.0.0.0 exposes the designer "
        "to the network and requires a token)",
    )
    p.add_argument("--port", type=int, default=8000, help="HTTP port (default 8000; 0: any free)")
    p.add_argument(
        "--viser-port", type=int, default=8080, help="viser editor port (default 8080; 0: any free)"
    )
    p.add_argument("--kicks", metavar="DIR", default=None, help="kick library (default: kicks/)")
    p.add_argument("--robot", default="darwin_op", help="robot opened first (default darwin_op)")
    p.add_argument(
        "--kick",
        default=None,
        help=f"kick opened first (default {DEFAULT_KICK}, else the robot's first, else a new one)",
    )
    p.add_argument(
        "--token",
        type=access_token,
        default=None,
        help="access token every client must present (?token=T in the URL, then a cookie): "
        "letters, digits and ._~- ; default: none on loopback, a generated one on any other host",
    )
    p.add_argument(
        "--plain-lighting",
        dest="full_lighting",
        action="store_false",
        help="tabs open without shadows and environment light (each tab can turn them on): for "
        "browsers without a GPU, which draw full lighting in software at a few frames a second",
    )


def access_token(value: str) -> str:
    """``--token``'s value, or :class:`argparse.ArgumentTypeError` naming the rule it breaks
    (argparse then prints one usage line and exits 2)."""
    from server.guard.addresses import token_problem

    problem = token_problem(value)
    if problem is not None:
        raise argparse.ArgumentTypeError(problem)
    return value


def _fail(message: str) -> int:
    print(f"kick-designer serve: {message}", file=sys.stderr)
    return 2


def opened_kick(args: argparse.Namespace, kicks_dir: Path) -> tuple[str | None, str | None]:
    """(kick to open, None), or (None, the usage error naming the known robots or kicks)."""
    from designer.robot.platform import list_robots
    from server.store import KickStore

    robots = list_robots(args.robots)
    if args.robot not in robots:
        return None, f"--robot {args.robot}: unknown robot; known robots: {', '.join(robots)}"
    try:
        names = KickStore(kicks_dir).names(args.robot)
    except Exception as exc:  # a kicks folder that cannot be listed
        return None, f"--kicks {kicks_dir}: cannot be read ({type(exc).__name__})"
    if args.kick is None:
        return (DEFAULT_KICK if DEFAULT_KICK in names or not names else names[0]), None
    if args.kick not in names:
        known = ", ".join(names) or "(none yet)"
        return None, f"--kick {args.kick}: no such {args.robot} kick; known kicks: {known}"
    return args.kick, None


def announce(designer: Designer, host: str) -> list[str]:
    """The lines ``serve`` prints: every address of the editor and the API, and for a host
    that is not loopback the warning."""
    from server.guard import addresses

    lines = [f"kick-designer: 3D editor at {u}" for u in designer.editor_urls]
    lines += [f"kick-designer: kick library and API at {u} (docs at /docs)" for u in designer.urls]
    if not addresses.is_loopback(host):
        lines.append(
            f"kick-designer: WARNING: --host {host} exposes the designer to every machine that "
            "can reach these addresses; anyone with the token can read, change and overwrite "
            "kicks, and the traffic (token included) is not encrypted (plain HTTP): use it on a "
            "network you trust"
        )
    return lines


def run(args: argparse.Namespace) -> int:
    for name in ("port", "viser_port"):
        value = getattr(args, name)
        if not 0 <= value <= 65535:
            return _fail(f"--{name.replace('_', '-')} {value}: not a port")
    try:
        from server.app import DEFAULT_KICKS, serve_forever, start
    except ImportError as exc:
        return _fail(
            f"the web extra is not installed ({exc.name}): pip install -e '.[web]'",
        )
    kicks_dir = Path(args.kicks) if args.kicks is not None else DEFAULT_KICKS
    kick, problem = opened_kick(args, kicks_dir)
    if problem is not None:
        return _fail(problem)
    assert kick is not None
    try:
        designer = start(
            host=args.host,
            port=args.port,
            viser_port=args.viser_port,
            kicks_dir=kicks_dir,
            robots_dir=args.robots,
            open_robot=args.robot,
            open_kick=kick,
            background=False,
            token=args.token,
            full_lighting=args.full_lighting,
        )
    except OSError as exc:
        return _fail(f"cannot listen on {args.host}: {exc.strerror or exc}")

    def ready() -> None:
        print(f"kick-designer: opening {args.robot}/{kick}")
        for line in announce(designer, args.host):
            print(line)
        sys.stdout.flush()

    serve_forever(designer, ready)
    return 0
