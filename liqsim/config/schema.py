"""Run-spec schema: one pydantic model per top-level section, defaults in SI units.

Every key has a default except where marked required; unknown keys are rejected so that a
typo (`contact.knn`) is an error, not a silently ignored setting. Numbers are finite;
a boolean is never a number (YAML reads `yes`/`true` as one) and a count takes integral
values only, while numeric strings such as "1e8" (how YAML 1.1 reads `1e8`) are numbers.
See docs/spec.md ("Values").
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    SerializerFunctionWrapHandler,
    Tag,
    field_validator,
    model_serializer,
    model_validator,
)

from liqsim.records import UNITS, normalize_unit

# a number followed by a unit: "10 cm", "5Hz", "1e8 N/m"
_WITH_UNIT = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*[a-zA-Z%/°µ]")


def _real(value):
    """A finite number: not a boolean (YAML's `true`, `yes`, `on` would pass as 1)."""
    if isinstance(value, bool):
        raise ValueError(f"A number is required, not the boolean {str(value).lower()}")
    if isinstance(value, float | str):
        try:
            number = float(value)
        except ValueError:
            if isinstance(value, str) and _WITH_UNIT.match(value):
                raise ValueError(
                    "A number is required, without a unit: values are in SI units (m, s, "
                    "kg, Pa; frequencies in Hz), e.g. 0.1 for 10 cm"
                ) from None
            return value  # pydantic names what is wrong with the string
        if not math.isfinite(number):
            raise ValueError("A finite number is required")
    return value


def _count(value):
    """A whole number: not a boolean; an integral float or numeric string ("1e3") is one."""
    value = _real(value)
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            raise ValueError("A whole number is required") from None
        if number.is_integer():
            return int(number)
    return value


Real = BeforeValidator(_real)
Count = BeforeValidator(_count)
FiniteFloat = Annotated[float, Real, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Real, Field(gt=0, allow_inf_nan=False)]
NonNegFloat = Annotated[float, Real, Field(ge=0, allow_inf_nan=False)]


def Fraction(**bounds) -> type:  # noqa: N802 - a type factory
    """A finite float within `bounds` (pydantic's gt/ge/lt/le)."""
    return Annotated[float, Real, Field(allow_inf_nan=False, **bounds)]


class Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class Diameter(Section):
    """Grain diameter distribution (m)."""

    distribution: Literal["truncated_normal", "uniform", "constant"] = "truncated_normal"
    mean: PositiveFloat = 0.01
    std: NonNegFloat = 0.01
    min: PositiveFloat = 0.008
    max: PositiveFloat = 0.012

    @model_validator(mode="after")
    def _bounds(self) -> Diameter:
        if self.distribution != "constant" and self.min > self.max:
            raise ValueError(f"min ({self.min}) must not exceed max ({self.max})")
        if self.distribution == "truncated_normal" and not (self.min <= self.mean <= self.max):
            raise ValueError(
                f"mean ({self.mean}) must lie within [min, max] = [{self.min}, {self.max}]"
            )
        return self


class Grains(Section):
    diameter: Diameter = Diameter()
    density: PositiveFloat = 2640.0


class Preparation(Section):
    """Packing preparation: dry sedimentation, shaking at `gamma` (Γ = Aω²/g), relaxation.

    docs/packing.md says why the sedimentation runs at `deposition_friction`.
    """

    shake_time: NonNegFloat = 0.53
    gamma: NonNegFloat = 0.042
    frequency: PositiveFloat = 12.0
    relax_time: NonNegFloat = 0.13
    settle_time: PositiveFloat | None = None  # None: until kinetic energy is negligible
    # "negligible" kinetic energy, as a fraction of N m_mean g d_mean (the energy of lifting
    # every grain by one diameter)
    kinetic_energy_tol: PositiveFloat = 1e-5
    max_settle_time: PositiveFloat = 5.0  # s, a guard for sedimentation and relaxation
    # sedimentation only (docs/packing.md): the contact friction while the grains settle
    # (restored to `contact.friction` before the shaking) and the normal stiffness (N/m;
    # never stiffer than the run's, k_t and γ scaled as by `contact.softening`); the layer
    # is relaxed with the run's contact law before the shaking
    deposition_friction: NonNegFloat = 0.1
    deposition_kn: PositiveFloat = 1.0e6
    # vertical pitch of the initial lattice in largest diameters (1.05: tight; larger: a
    # dilute cloud that lands harder, docs/packing.md)
    row_pitch: Annotated[float, Real, Field(ge=1.05, allow_inf_nan=False)] = 1.05
    # contact softening and time-step factor the packing is prepared at (None: the run's
    # `contact.softening` / `time.dt_factor`); 1.0 and 0.1 let a run with other fidelity
    # knobs start from the papers' packing (docs/packing.md)
    softening: Fraction(gt=0, le=1) | None = None
    dt_factor: PositiveFloat | None = None


class Layer(Section):
    width: PositiveFloat = 0.8
    height: PositiveFloat = 0.28
    packing: str | None = None
    preparation: Preparation = Preparation()


class Contact(Section):
    """Linear spring-dashpot normal law, Cundall-Strack tangential spring with Coulomb cap.

    `damping` is γ (s⁻¹) applied to the effective mass m_eff = m_i m_j/(m_i+m_j):
    F_n = k_n δ − γ m_eff v_n. Give `restitution` instead to derive γ for mean grains.
    `tangential_damping_ratio` adds a tangential dashpot γ_t = ratio × γ (on m_eff) to the
    spring, F_t = −k_t ξ − γ_t m_eff v_t (0, none, as the papers state; LAMMPS's
    gran/hooke/history default is 0.5).
    `rolling_friction` μ_r adds a rolling-resistance torque of at most μ_r R* F_n against the
    pair's relative rotation (0, none, as the papers state; liqsim.grains.contact.rolling_torque).
    """

    kn: PositiveFloat = 1.0e8
    kt: NonNegFloat = 2.64e8
    damping: NonNegFloat | None = 2.16e5
    # the clamped linear law cannot rebound less than e^-2 = 0.135 (critical damping)
    restitution: Fraction(ge=0.14, le=1) | None = None
    friction: NonNegFloat = 0.5
    tangential_damping_ratio: NonNegFloat = 0.0
    rolling_friction: NonNegFloat = 0.0
    # fidelity knob: k_n and k_t are multiplied by `softening` and γ by sqrt(softening),
    # which keeps the restitution (a function of γ/sqrt(k_n/m_eff)) and allows a time step
    # 1/sqrt(softening) times larger; see docs/fidelity.md for what it costs in accuracy
    softening: Fraction(gt=0, le=1) = 1.0

    @model_validator(mode="before")
    @classmethod
    def _restitution_replaces_damping(cls, data):
        if isinstance(data, dict) and data.get("restitution") is not None:
            if data.get("damping") is not None:
                raise ValueError("give either `damping` or `restitution`, not both")
            data = {**data, "damping": None}
        return data

    @model_validator(mode="after")
    def _some_damping(self) -> Contact:
        if self.damping is None and self.restitution is None:
            raise ValueError("give `damping` (1/s, on m_eff) or `restitution`")
        return self


class Fluid(Section):
    mode: Literal["dry", "hpp", "dpp"] = "hpp"
    density: PositiveFloat = 1000.0
    viscosity: PositiveFloat = 1.0e-3
    compressibility: PositiveFloat = 4.5e-10
    permeability: PositiveFloat | None = None
    alpha: PositiveFloat | None = None
    water_level: Literal["top"] | PositiveFloat = "top"
    grid_spacing: PositiveFloat = 2.0
    scheme: Literal["backward_euler", "crank_nicolson", "explicit", "quasi_static"] = (
        "backward_euler"
    )
    linear_solver: str = "cholesky_banded"
    update_interval: Literal["auto"] | Annotated[int, Count, Field(ge=1)] = "auto"
    allow_unstable: bool = False

    @model_validator(mode="after")
    def _one_permeability(self) -> Fluid:
        if self.permeability is not None and self.alpha is not None:
            raise ValueError("give either `permeability` (kappa0) or `alpha`, not both")
        return self


class Until(Section):
    front_height: Fraction(gt=0, le=1) | None = None


# keys that only a `record` event reads
RECORD_KEYS = ("file", "units", "start", "end", "scale_to_pga")


class ShakeEvent(Section):
    """One shaking event; `record` events read a ground-motion file (liqsim.records)."""

    waveform: Literal["sine", "one_minus_cos", "record"]
    amplitude: NonNegFloat = 0.0
    frequency: PositiveFloat = 1.0
    duration: PositiveFloat | None = None
    until: Until | None = None
    file: str | None = None
    units: str | None = None
    start: FiniteFloat | None = None
    end: FiniteFloat | None = None
    scale: FiniteFloat = 1.0
    scale_to_pga: PositiveFloat | None = None

    @field_validator("units")
    @classmethod
    def _known_units(cls, v):
        if v is not None and normalize_unit(v) not in UNITS:
            raise ValueError(f"Allowed units: {', '.join(UNITS)}")
        return v

    @model_validator(mode="after")
    def _ends(self) -> ShakeEvent:
        if self.waveform == "record":
            if not self.file:
                raise ValueError(
                    "A `record` event needs `file` (a PEER .AT2 file or a CSV with a header)"
                )
            if self.start is not None and self.end is not None and self.start >= self.end:
                raise ValueError(f"`start` ({self.start}) must be before `end` ({self.end})")
            if self.scale_to_pga is not None and self.scale != 1.0:
                raise ValueError("Give either `scale` or `scale_to_pga`, not both")
        else:
            given = [k for k in RECORD_KEYS if getattr(self, k) is not None]
            if self.scale != 1.0:
                given.append("scale")
            if given:
                raise ValueError(
                    f"`{given[0]}` applies to `waveform: record` events only, not to "
                    f"`{self.waveform}`"
                )
            if self.duration is None and self.until is None:
                raise ValueError("a shaking event needs `duration` or `until`")
        return self


class RestEvent(Section):
    rest: PositiveFloat


def _event_kind(value) -> str | None:
    """Which event a schedule entry is: a mapping with `rest` is a rest, else shaking."""
    if isinstance(value, dict):
        return "RestEvent" if "rest" in value else "ShakeEvent"
    if isinstance(value, RestEvent | ShakeEvent):
        return type(value).__name__
    return None


# a schedule entry; tags are class names so that error locations can drop them
Event = Annotated[
    Union[Annotated[ShakeEvent, Tag("ShakeEvent")], Annotated[RestEvent, Tag("RestEvent")]],  # noqa: UP007
    Discriminator(
        _event_kind,
        custom_error_type="event_type",
        custom_error_message="An event is a mapping: {waveform: ..., ...} or {rest: seconds}",
    ),
]


class Time(Section):
    dt_factor: PositiveFloat = 0.1
    dt: PositiveFloat | None = None


class Output(Section):
    path: Annotated[str, Field(min_length=1)] = "out.nc"
    interval: PositiveFloat = 0.01
    bin_height: PositiveFloat = 2.0
    checkpoint_interval: PositiveFloat = 300.0
    snapshot_interval: PositiveFloat | None = None


class Front(Section):
    """The drained compaction-front theory (`model: front`)."""

    phi0: Fraction(gt=0, lt=1) = 0.40
    delta_phi: Fraction(gt=0, lt=1) | None = 0.004
    calibration: str | None = None
    z0: NonNegFloat = 0.0
    t_i: NonNegFloat = 0.0
    grid_points: Annotated[int, Count, Field(ge=2, le=100000)] = 200


class RunSpec(Section):
    name: str = "liqsim-run"
    seed: Annotated[int, Count, Field(ge=0)] = 1
    model: Literal["dem", "front"] = "dem"
    # named fidelity preset (liqsim/config/fidelity.py, docs/fidelity.md): `build_spec`
    # fills the knobs the spec leaves out with it; `paper` sets none
    fidelity: Literal["paper", "fast", "explore"] = "paper"
    grains: Grains = Grains()
    layer: Layer = Layer()
    contact: Contact = Contact()
    fluid: Fluid = Fluid()
    shaking: list[Event] = Field(
        default_factory=lambda: [
            ShakeEvent(waveform="sine", amplitude=4.31e-4, frequency=12.04, duration=1.0)
        ]
    )
    time: Time = Time()
    output: Output = Output()
    front: Front = Front()
    # how `build_spec` resolved the fidelity knobs (liqsim.config.fidelity.Resolution)
    _fidelity: Any = PrivateAttr(default=None)

    @model_serializer(mode="wrap")
    def _dump(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        # `paper` (the default) is left out of dumps, so that the stored config of a spec
        # without presets, and the comparisons of resume and sweeps, are as before the key
        data = handler(self)
        if self.fidelity == "paper":
            data.pop("fidelity", None)
        return data

    @field_validator("shaking")
    @classmethod
    def _nonempty(cls, v):
        if len(v) == 0:
            raise ValueError("the schedule needs at least one event")
        return v

    @model_validator(mode="after")
    def _geometry(self) -> RunSpec:
        d = self.grains.diameter
        dmax = d.mean if d.distribution == "constant" else d.max
        if self.model == "dem" and self.layer.width < 2 * dmax:
            raise ValueError(
                f"layer.width ({self.layer.width} m) must be at least two of the largest grain "
                f"diameters ({2 * dmax} m)"
            )
        wl = self.fluid.water_level
        if wl != "top" and not math.isfinite(wl):
            raise ValueError("fluid.water_level must be `top` or a finite height")
        return self
