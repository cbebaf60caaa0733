"""Case files: TOML -> :class:`CaseConfig` (SI), sweeps -> one case per combination."""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._exceptions import ConfigError, ParameterError
from ..meshing.geometry import VIKING_RATIOS, DgbGeometry
from ._sections import (
    AirBoxSection,
    CanopySection,
    CaseSection,
    DescentSection,
    FabricSection,
    FlowSection,
    HpcSection,
    InflationSection,
    LinesSection,
    MeshSection,
    PayloadSection,
    RunSection,
    SolverSection,
    TapesSection,
)

__all__ = ["SECTIONS", "CaseConfig", "Sweep", "load_case", "load_sweep", "parse_overrides"]

#: TOML table name -> section class (the registry the loader and error messages read).
SECTIONS: dict[str, type] = {
    cls.table: cls
    for cls in (CaseSection, CanopySection, LinesSection, TapesSection, FabricSection,
                PayloadSection,
                FlowSection, MeshSection, AirBoxSection, RunSection, SolverSection,
                HpcSection, InflationSection, DescentSection)
}
_KIND_TAGS = {"infinite_mass": "im", "finite_mass": "fm", "empty_tunnel": "et"}
#: Short tags for frequently swept parameters in case ids.
_ID_TAGS = {"flow.speed_m_s": "v", "flow.angle_of_attack_rad": "a", "payload.mass_kg": "m"}


@dataclass(frozen=True, kw_only=True, slots=True)
class CaseConfig:
    """One resolved case, every value in SI.

    Build it with :func:`load_case`, :func:`load_sweep` or :meth:`from_dict`; derive variants
    with :meth:`with_value`. Each field is one TOML table of the case file; its keys, units,
    defaults and rules are listed in docs/case_keys.md.

    Parameters
    ----------
    case : CaseSection, default: CaseSection()
        ``[case]``: name, case kind (infinite or finite mass), deck unit system.
    canopy : CanopySection, default: CanopySection()
        ``[canopy]``: DGB canopy dimensions (D0 and proportions, or explicit).
    lines : LinesSection, default: LinesSection()
        ``[lines]``: suspension lines (count, length, cord).
    tapes : TapesSection, default: TapesSection()
        ``[tapes]``: radial and circumferential reinforcement tapes (width, mass, EA).
    fabric : FabricSection, default: FabricSection()
        ``[fabric]``: orthotropic canopy membrane material.
    payload : PayloadSection, default: PayloadSection()
        ``[payload]``: rigid cylinder below the confluence point.
    flow : FlowSection, default: FlowSection()
        ``[flow]``: free-stream and deployment conditions.
    mesh : MeshSection, default: MeshSection()
        ``[mesh]``: structure mesh resolution and folding.
    air_box : AirBoxSection, default: AirBoxSection()
        ``[air_box]``: ALE air box extents, core and grading.
    run : RunSection, default: RunSection()
        ``[run]``: simulated time and output intervals.
    solver : SolverSection, default: SolverSection()
        ``[solver]``: LS-DYNA executable and numerical settings.
    hpc : HpcSection, default: HpcSection()
        ``[hpc]``: Slurm job-array settings.
    inflation : InflationSection, default: InflationSection()
        ``[inflation]``: embedded semi-empirical inflation model.
    descent : DescentSection, default: DescentSection()
        ``[descent]``: descent model and Monte Carlo settings.

    Raises
    ------
    ParameterError
        When the sections do not give a valid canopy geometry (see :attr:`geometry`).
    """

    case: CaseSection = dataclasses.field(default_factory=CaseSection)
    canopy: CanopySection = dataclasses.field(default_factory=CanopySection)
    lines: LinesSection = dataclasses.field(default_factory=LinesSection)
    tapes: TapesSection = dataclasses.field(default_factory=TapesSection)
    fabric: FabricSection = dataclasses.field(default_factory=FabricSection)
    payload: PayloadSection = dataclasses.field(default_factory=PayloadSection)
    flow: FlowSection = dataclasses.field(default_factory=FlowSection)
    mesh: MeshSection = dataclasses.field(default_factory=MeshSection)
    air_box: AirBoxSection = dataclasses.field(default_factory=AirBoxSection)
    run: RunSection = dataclasses.field(default_factory=RunSection)
    solver: SolverSection = dataclasses.field(default_factory=SolverSection)
    hpc: HpcSection = dataclasses.field(default_factory=HpcSection)
    inflation: InflationSection = dataclasses.field(default_factory=InflationSection)
    descent: DescentSection = dataclasses.field(default_factory=DescentSection)

    def __post_init__(self) -> None:
        self.geometry  # noqa: B018  (cross-section validation: the geometry must be valid)

    @property
    def geometry(self) -> DgbGeometry:
        """The canopy geometry (DgbGeometry) from the canopy and lines sections."""
        c, ln = self.canopy, self.lines
        if c.proportions == "viking":
            g = DgbGeometry.from_ratios(c.nominal_diameter_m, VIKING_RATIOS,
                                        vent_diameter_m=c.vent_diameter_m,
                                        line_length_m=ln.length_m, n_gores=c.n_gores,
                                        n_lines=ln.count)
        else:
            g = DgbGeometry(disk_diameter_m=c.disk_diameter_m, gap_height_m=c.gap_height_m,
                            band_height_m=c.band_height_m, vent_diameter_m=c.vent_diameter_m,
                            n_gores=c.n_gores, line_length_m=ln.length_m, n_lines=ln.count)
            if (c.nominal_diameter_m is not None
                    and abs(g.nominal_diameter_m / c.nominal_diameter_m - 1) > 1e-3):
                raise ParameterError(
                    f"CanopySection: 'nominal_diameter_m' ({c.nominal_diameter_m} m) disagrees "
                    f"with the explicit dimensions, which give D0 = {g.nominal_diameter_m:.4f} m "
                    "(rule: within 0.1 %); omit it or fix the dimensions.")
        return g

    @property
    def case_id(self) -> str:
        """Stable case id: the explicit one, else ``<name>_<kind tag>``."""
        if self.case.case_id:
            return self.case.case_id
        return f"{self.case.name}_{_KIND_TAGS[self.case.kind]}"

    @property
    def reference_area_m2(self) -> float:
        """S0 = pi D0^2 / 4 [m2]."""
        return self.geometry.nominal_area_m2

    def value(self, dotted: str) -> Any:
        """The value at ``section.field``."""
        section, name = _split(dotted)
        return getattr(getattr(self, section), name)

    def with_value(self, dotted: str, value: Any) -> CaseConfig:
        """A copy with ``section.field`` replaced (validated like a loaded value)."""
        section, name = _split(dotted)
        new_section = dataclasses.replace(getattr(self, section), **{name: value})
        return dataclasses.replace(self, **{section: new_section})

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Nested plain dict in SI (JSON/TOML ready); ``case.case_id`` is always filled."""
        out: dict[str, dict[str, Any]] = {}
        for f in dataclasses.fields(self):
            sec = getattr(self, f.name)
            out[f.name] = {k: list(v) if isinstance(v, tuple) else v
                           for k, v in ((g.name, getattr(sec, g.name))
                                        for g in dataclasses.fields(sec))}
        out["case"]["case_id"] = self.case_id
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Mapping[str, Any]], *,
                  source: str = "<dict>") -> CaseConfig:
        """Inverse of :meth:`to_dict`; also accepts ``_deg`` keys. Unknown keys are errors."""
        return _build(data, source=source)


def _split(dotted: str) -> tuple[str, str]:
    parts = dotted.split(".")
    if len(parts) != 2 or parts[0] not in SECTIONS:
        raise ConfigError(f"Unknown parameter {dotted!r}: expected 'section.key' with section "
                          f"one of: {', '.join(SECTIONS)}.")
    names = {f.name for f in dataclasses.fields(SECTIONS[parts[0]])}
    if parts[1] not in names:
        raise ConfigError(f"Unknown key {dotted!r}. Known keys in [{parts[0]}]: "
                          f"{', '.join(sorted(names))}.")
    return parts[0], parts[1]


def _normalise_key(section: str, key: str, value: Any, source: str) -> tuple[str, Any]:
    """Map a TOML key to its field, converting ``_deg`` to ``_rad`` once."""
    cls = SECTIONS[section]
    names = {f.name for f in dataclasses.fields(cls)}
    if key in names:
        return key, value
    if key.endswith("_deg") and key[:-4] + "_rad" in names:
        def conv(v: Any) -> Any:
            numeric = isinstance(v, (int, float)) and not isinstance(v, bool)
            return math.radians(v) if numeric else v

        if isinstance(value, list):
            return key[:-4] + "_rad", [conv(v) for v in value]
        return key[:-4] + "_rad", conv(value)
    shown = sorted(n[:-4] + "_deg" if n.endswith("_rad") else n for n in names)
    raise ConfigError(f"{source}: unknown key '{section}.{key}' (value {value!r}). "
                      f"Known keys in [{section}]: {', '.join(shown)}.")


def _coerce(cls: type, name: str, value: Any) -> Any:
    """TOML integers are fine for float fields; lists become tuples."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    rule = f.metadata.get("rule")
    if rule in {"positive", "nonnegative", "finite", "interval", "optional_positive"} \
            and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, list):
        return tuple(value)
    return value


def _build(data: Mapping[str, Any], *, source: str) -> CaseConfig:
    sections: dict[str, Any] = {}
    for table, content in data.items():
        if table == "sweep":
            continue
        if table not in SECTIONS:
            raise ConfigError(f"{source}: unknown table [{table}]. Known tables: "
                              f"{', '.join(SECTIONS)}, sweep.")
        if not isinstance(content, Mapping):
            raise ConfigError(f"{source}: [{table}] must be a table of key = value pairs. "
                              f"Got {content!r} instead.")
        cls = SECTIONS[table]
        kwargs = {}
        for key, value in content.items():
            field_name, v = _normalise_key(table, key, value, source)
            kwargs[field_name] = _coerce(cls, field_name, v)
        try:
            sections[table] = cls(**kwargs)
        except ParameterError as err:
            raise ConfigError(f"{source}: [{table}] {err}") from err
    try:
        return CaseConfig(**sections)
    except ParameterError as err:
        raise ConfigError(f"{source}: {err}") from err


def _read_toml(path: str | os.PathLike) -> dict[str, Any]:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigError(f"Cannot read case file {str(p)!r}: {err.strerror}.") from err
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{p}: not valid TOML: {err}.") from err


def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """Parse ``section.key=value`` strings (values in TOML syntax; bare words are strings).

    Parameters
    ----------
    items : iterable of str
        Override strings as given to ``--set``, e.g. ``"flow.speed_m_s=30"`` or
        ``"sweep.flow.speed_m_s=[20, 30]"``; keys are not checked here.

    Returns
    -------
    dict
        Dotted key -> parsed value, later items winning.

    Raises
    ------
    ConfigError
        When an item has no ``=`` or its key no ``.``.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or "." not in key:
            raise ConfigError(f"--set {item!r}: expected section.key=value, e.g. "
                              "flow.speed_m_s=30.")
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        out[key] = value
    return out


def _apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    data = {k: dict(v) if isinstance(v, Mapping) else v for k, v in data.items()}
    for dotted, value in overrides.items():
        head, _, tail = dotted.partition(".")
        if head == "sweep":
            sec, _, key = tail.partition(".")
            data.setdefault("sweep", {}).setdefault(sec, {})[key] = value
        else:
            data.setdefault(head, {})[tail] = value
    return data


@dataclass(frozen=True, kw_only=True, slots=True)
class Sweep:
    """A base case plus lists of values per parameter; :meth:`cases` is the expansion.

    Attributes
    ----------
    base : CaseConfig
        The case every combination starts from.
    axes : tuple of (str, tuple)
        ``("section.field", values)`` in file order; the expansion is their Cartesian
        product, the first axis varying slowest.
    """

    base: CaseConfig
    axes: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    def cases(self) -> list[CaseConfig]:
        """One validated CaseConfig per combination, each with a stable, unique case id."""
        if not self.axes:
            return [self.base]
        keys = [k for k, _ in self.axes]
        out = []
        for combo in itertools.product(*(v for _, v in self.axes)):
            cfg = self.base
            for k, v in zip(keys, combo, strict=True):
                cfg = cfg.with_value(k, v)
            tags = [_KIND_TAGS[cfg.case.kind]]
            for k, v in zip(keys, combo, strict=True):
                if k == "case.kind":
                    continue
                tags.append(_id_tag(k, v))
            cid = "_".join([self.base.case.name, *tags])
            out.append(cfg.with_value("case.case_id", cid))
        ids = [c.case_id for c in out]
        if len(set(ids)) != len(ids):
            dup = sorted({i for i in ids if ids.count(i) > 1})
            raise ConfigError(f"Sweep: repeated values give duplicate case ids {dup}.")
        return out

    def __len__(self) -> int:
        return math.prod(len(v) for _, v in self.axes) if self.axes else 1


def _id_tag(key: str, value: Any) -> str:
    tag = _ID_TAGS.get(key, key.split(".")[1])
    if key.endswith("_rad"):
        value = round(math.degrees(value), 6)
    if isinstance(value, float):
        text = f"{value:g}"
    else:
        text = str(value)
    return tag + text.replace("-", "m").replace(".", "p").replace("+", "")


def load_case(path: str | os.PathLike, *, overrides: Mapping[str, Any] | Sequence[str] = ()
              ) -> CaseConfig:
    """Read one case from TOML. A file with a [sweep] table is refused (use load_sweep).

    Parameters
    ----------
    path : str or os.PathLike
        The TOML case file.
    overrides : mapping or sequence of str, default: ()
        Values replacing those of the file before validation: ``{"section.key": value}``
        or ``section.key=value`` strings (see :func:`parse_overrides`); ``sweep.`` keys set
        sweep lists.

    Returns
    -------
    CaseConfig

    Raises
    ------
    ConfigError
        When the file cannot be read, is invalid, or has a [sweep] table.
    """
    sweep = load_sweep(path, overrides=overrides)
    if sweep.axes:
        raise ConfigError(f"{path}: has a [sweep] table with {len(sweep)} cases; "
                          "use load_sweep (or a command that runs sweeps).")
    return sweep.base


def load_sweep(path: str | os.PathLike, *, overrides: Mapping[str, Any] | Sequence[str] = ()
               ) -> Sweep:
    """Read a case file with an optional [sweep] table (sub-tables per section, lists).

    Parameters
    ----------
    path : str or os.PathLike
        The TOML case file.
    overrides : mapping or sequence of str, default: ()
        Values replacing those of the file before validation: ``{"section.key": value}``
        or ``section.key=value`` strings (see :func:`parse_overrides`); ``sweep.`` keys set
        sweep lists.

    Returns
    -------
    Sweep
        With no axes when the file has no [sweep] table.

    Raises
    ------
    ConfigError
        When the file cannot be read or is invalid, or a sweep combination is invalid
        (every combination is validated here).
    """
    data = _read_toml(path)
    if not isinstance(overrides, Mapping):
        overrides = parse_overrides(overrides)
    data = _apply_overrides(data, overrides)
    base = _build(data, source=str(path))
    axes = []
    for sec, content in (data.get("sweep") or {}).items():
        if sec not in SECTIONS or not isinstance(content, Mapping):
            raise ConfigError(f"{path}: [sweep.{sec}] must name a section, one of: "
                              f"{', '.join(SECTIONS)}.")
        for key, values in content.items():
            field_name, vals = _normalise_key(sec, key, values, str(path))
            if not isinstance(vals, list) or not vals:
                raise ConfigError(f"{path}: sweep value 'sweep.{sec}.{key}' must be a "
                                  f"non-empty list. Got {values!r} instead.")
            vals = [_coerce(SECTIONS[sec], field_name, v) for v in vals]
            axes.append((f"{sec}.{field_name}", tuple(vals)))
    sweep = Sweep(base=base, axes=tuple(axes))
    try:
        sweep.cases()  # validate every combination now, not half-way through writing
    except ParameterError as err:
        if isinstance(err, ConfigError):
            raise
        raise ConfigError(f"{path}: a sweep combination is invalid: {err}") from err
    return sweep
