"""Balls and playing surfaces as named, sourced records: ``robots/balls.toml`` and
``robots/surfaces.toml`` (beside the platform folders; the shipped ones when a platforms folder
has none).

A figure known only within limits is a :class:`Ranged` (nominal, low, high);
``kick-designer simulate --uncertainty`` runs a kick at both ends of each. Units: m, kg, s.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Literal, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..errors import FieldError, PlatformError, SpecValueError
from ..files import FileAccessError, read_regular

BALLS_FILE = "balls.toml"
SURFACES_FILE = "surfaces.toml"
MAX_RECORDS_BYTES = 256 * 1024
GRAVITY = 9.81
SHIPPED_DIR = Path(__file__).resolve().parents[2] / "robots"

_SPEC = ConfigDict(extra="forbid", frozen=True)
R = TypeVar("R")


class Ranged(BaseModel):
    """A figure known within limits: ``nominal`` in [``low``, ``high``]."""

    model_config = _SPEC
    nominal: float
    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self) -> Ranged:
        if not (self.low <= self.nominal <= self.high):
            raise SpecValueError(
                f"needs low <= nominal <= high, got {self.low} <= {self.nominal} <= {self.high}"
            )
        return self

    def at(self, end: Literal["nominal", "low", "high"]) -> Ranged:
        """This figure with its nominal moved to ``end`` (the range kept)."""
        return self.model_copy(update={"nominal": getattr(self, end)})


class Ball(BaseModel):
    """A ball: ``diameter_m``, ``mass_kg``, ``construction`` (``solid``: uniform sphere,
    I = 2/5·m·r²; ``shell``: thin hollow sphere, I = 2/3·m·r²), ``restitution`` on a rigid
    surface (the robot's foot is taken as rigid against the ball), ``contact_time_s`` of one
    impact (sets the contact's stiffness), the ``league`` and ``years`` it was played in, and
    its ``sources``."""

    model_config = _SPEC
    id: str = ""
    name: str
    league: str
    years: str
    diameter_m: float = Field(gt=0, le=1)
    mass_kg: float = Field(gt=0, le=10)
    construction: Literal["solid", "shell"]
    restitution: Ranged
    contact_time_s: Ranged
    sources: tuple[str, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _bounded(self) -> Ball:
        if not (self.restitution.low >= 0.05 and self.restitution.high <= 0.98):
            raise SpecValueError("restitution: needs 0.05 <= low and high <= 0.98")
        if not (self.contact_time_s.low >= 0.0005 and self.contact_time_s.high <= 0.05):
            raise SpecValueError("contact_time_s: needs 0.0005 s <= low and high <= 0.05 s")
        return self

    @property
    def radius_m(self) -> float:
        return self.diameter_m / 2

    @property
    def inertia_factor(self) -> float:
        """I / (m·r²): 2/5 for a solid ball, 2/3 for a shell."""
        return 0.4 if self.construction == "solid" else 2.0 / 3.0


class Surface(BaseModel):
    """A playing surface: ``sliding_friction`` (Coulomb coefficient of feet and ball on it),
    ``rolling_deceleration_mps2`` of a ball rolling on it without slipping, the ball's
    ``ball_restitution`` on it when a source gives one (None: the ball's own), the
    ``torsional_friction_m`` lever arm, and its ``sources``."""

    model_config = _SPEC
    id: str = ""
    name: str
    sliding_friction: Ranged
    rolling_deceleration_mps2: Ranged
    ball_restitution: Ranged | None = None
    torsional_friction_m: float = Field(ge=0, le=0.1)
    sources: tuple[str, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _bounded(self) -> Surface:
        if not (self.sliding_friction.low >= 0.05 and self.sliding_friction.high <= 3.0):
            raise SpecValueError("sliding_friction: needs 0.05 <= low and high <= 3")
        r = self.rolling_deceleration_mps2
        if not (r.low >= 0.01 and r.high <= 5.0):
            raise SpecValueError("rolling_deceleration_mps2: needs 0.01 <= low and high <= 5 m/s²")
        return self


def rolling_torque_nm(ball: Ball, surface: Surface) -> float:
    """The rolling-resistance torque (N·m) that decelerates ``ball`` rolling without slipping on
    ``surface`` at its rolling deceleration a, whatever its speed: about the contact point
    M = I_c·a/r with I_c = m·r²·(1 + k) (k = I/(m·r²)), so M = a·m·r·(1 + k) (a lever arm
    μ = M/(m·g) in MuJoCo's terms)."""
    a = surface.rolling_deceleration_mps2.nominal
    return a * ball.mass_kg * ball.radius_m * (1.0 + ball.inertia_factor)


def _exit(zeta: float) -> tuple[float, float]:
    """A spring-damper contact that only pushes (ω = 1, entry speed 1, damping ratio ``zeta``):
    the time its force k·p + c·ṗ falls to zero (the ball leaves) and the speed it leaves with.
    p(t) = e^(−ζt)·sin(ω_d·t)/ω_d; the force's first zero lies before the spring's (t = π/ω_d)."""
    wd = math.sqrt(1.0 - zeta * zeta)

    def depth_rate(t: float) -> tuple[float, float]:
        decay = math.exp(-zeta * t)
        return decay * math.sin(wd * t) / wd, decay * (
            math.cos(wd * t) - zeta / wd * math.sin(wd * t)
        )

    lo, hi = 0.0, math.pi / wd
    for _ in range(60):
        mid = (lo + hi) / 2
        p, v = depth_rate(mid)
        lo, hi = (mid, hi) if p + 2.0 * zeta * v > 0.0 else (lo, mid)
    return hi, -depth_rate(hi)[1]


def contact_solref(
    restitution: float, contact_time_s: float, impedance: float
) -> tuple[float, float]:
    """MuJoCo's (timeconst, dampratio) of a linear spring-damper contact, which only pushes,
    whose bounce has the coefficient of restitution ``restitution`` and lasts
    ``contact_time_s``, for a constraint impedance ``impedance`` (solimp's constant d: MuJoCo
    scales stiffness and damping by d: ζ = √d·dampratio, ω = √(d·k), k = 1/(d·timeconst·
    dampratio)²). The damping ratio is solved from the restitution (bisection on :func:`_exit`,
    which decreases with ζ)."""
    lo, hi = 0.0, 0.99
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _exit(mid)[1] > restitution else (lo, mid)
    zeta = (lo + hi) / 2
    omega = _exit(zeta)[0] / contact_time_s
    dampratio = zeta / math.sqrt(impedance)
    timeconst = math.sqrt(impedance) / (impedance * dampratio * omega)
    return timeconst, dampratio


def _records_file(root: Path, name: str) -> Path:
    """``root/name`` if it exists, else the shipped one."""
    path = root / name
    return path if path.is_file() else SHIPPED_DIR / name


def _read_table(path: Path) -> dict[str, object]:
    shown = path.name
    try:
        raw = read_regular(path, limit=MAX_RECORDS_BYTES, display=shown).data
        data = tomllib.loads(raw.decode("utf-8"))
    except FileAccessError as exc:
        raise PlatformError(str(exc)) from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise PlatformError(f"{shown}: {exc}") from None
    return data


def _format(exc: ValidationError, where: str) -> str:
    return "\n".join(
        f"{where}.{'.'.join(str(k) for k in e['loc'])}: {e['msg']}"
        for e in exc.errors(include_url=False)
    )


def load_balls(root: Path) -> dict[str, Ball]:
    """Every ball of ``root/balls.toml`` (the shipped file when ``root`` has none), by id;
    :class:`PlatformError` naming the record and field that breaks a rule."""
    path = _records_file(root, BALLS_FILE)
    out = {}
    for key, value in _read_table(path).items():
        try:
            out[key] = Ball.model_validate({**_table(value, path.name, key), "id": key})
        except ValidationError as exc:
            raise PlatformError(_format(exc, f"{path.name}: {key}")) from None
    return out


def load_surfaces(root: Path) -> dict[str, Surface]:
    """Every surface of ``root/surfaces.toml`` (else the shipped file), by id."""
    path = _records_file(root, SURFACES_FILE)
    out = {}
    for key, value in _read_table(path).items():
        try:
            out[key] = Surface.model_validate({**_table(value, path.name, key), "id": key})
        except ValidationError as exc:
            raise PlatformError(_format(exc, f"{path.name}: {key}")) from None
    return out


def _table(value: object, shown: str, key: str) -> dict[str, object]:
    if not isinstance(value, dict):
        raise PlatformError(f"{shown}: {key}: must be a table of the record's fields")
    return value


def pick(records: dict[str, R], name: str, field: str) -> R:
    """The record ``name``; :class:`designer.errors.FieldError` naming ``field`` and the known
    names when there is none."""
    if name not in records:
        known = ", ".join(sorted(records)) or "(none)"
        raise FieldError(field, f"{field} {name!r}: unknown; known are {known}")
    return records[name]
