"""``read_run(path)``: one entry point for LS-DYNA and embedded-model run directories.

:data:`RESULT_FORMATS` is the one registry of what a run directory may hold (d3plot family,
binout set, each ASCII database, solver logs, the embedded model's native files); each
entry says how to recognise its files. ``read_run`` reads whatever is there, converts the
deck's units to SI once, and returns a :class:`RunResult`. A file that cannot be read is
recorded in ``RunResult.problems`` with the reason and the rest of the run still reads.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._exceptions import ParameterError, ReadError
from ._area import DEFAULT_RESOLUTION
from ._ascii import ASCII_FORMATS, read_ascii
from ._binout import BINOUT_NAME, is_lsda, read_binout
from ._d3plot import AreaHistory, d3plot_area
from ._forces import find_force
from ._history import TimeHistory
from ._native import NATIVE_RESULT, read_native
from ._result import RunResult, Series, make_series
from ._status import _STDOUT_NAMES, read_status
from ._units import UNIT_SYSTEMS, get_unit_system

__all__ = ["RESULT_FORMATS", "ResultFormat", "read_run", "register_format"]

_DEFAULT_UNITS = "kg-m-s"
#: Extent of the open canopy in D0 used to size the pixels of every d3plot state when the
#: case is known: Dp/D0 is about 0.65 for a DGB (Knacke), 0.7 leaves room for overshoot.
OPEN_CANOPY_EXTENT_D0 = 0.7


@dataclass(frozen=True, kw_only=True, slots=True)
class ResultFormat:
    """One kind of file a run directory may hold.

    Parameters
    ----------
    name : str
        Format name (``d3plot``, ``binout``, ``glstat``, ``log``, ``embedded``).
    kind : str
        ``d3plot``, ``binout``, ``ascii``, ``log`` or ``native``.
    matches : callable
        ``matches(path) -> bool`` on a file of the directory.
    description : str
        What the file gives.
    """

    name: str
    kind: str
    matches: Callable[[Path], bool]
    description: str


#: The registry of run-directory file formats, in reading order.
RESULT_FORMATS: dict[str, ResultFormat] = {}


def register_format(fmt: ResultFormat) -> None:
    """Add (or replace) a run-directory file format.

    Parameters
    ----------
    fmt : ResultFormat
        The format; it is stored under ``fmt.name`` in :data:`RESULT_FORMATS`, replacing any
        format of that name in its place; a new name is tried after the registered ones (a
        file of a run directory takes the first format that matches it).
    """
    RESULT_FORMATS[fmt.name] = fmt


register_format(ResultFormat(name="embedded", kind="native",
                             matches=lambda p: p.name == NATIVE_RESULT,
                             description="embedded-model header and SI history"))
register_format(ResultFormat(name="d3plot", kind="d3plot",
                             matches=lambda p: p.name in ("d3plot", "d3plot.fz"),
                             description="state geometry: canopy projected area"))
register_format(ResultFormat(name="binout", kind="binout",
                             matches=lambda p: bool(BINOUT_NAME.match(p.name)),
                             description="binary time histories (all ASCII databases)"))
for _name, _fmt in ASCII_FORMATS.items():
    register_format(ResultFormat(name=_name, kind="ascii",
                                 matches=lambda p, n=_name: p.name.lower() == n,
                                 description=_fmt.description))
register_format(ResultFormat(name="log", kind="log",
                             matches=lambda p: bool(_STDOUT_NAMES.match(p.name)),
                             description="d3hsp, messag/mesNNNN, stdout: termination status"))


def detect_files(run_dir: Path) -> dict[str, list[Path]]:
    """Files of ``run_dir`` by registered format."""
    found: dict[str, list[Path]] = {}
    for p in sorted(run_dir.iterdir()):
        if not p.is_file():
            continue
        for fmt in RESULT_FORMATS.values():
            if fmt.matches(p):
                found.setdefault(fmt.name, []).append(p)
                break
    return found


def _flat(case) -> dict[str, Any]:
    return {f"{sec}.{k}": v for sec, vals in case.to_dict().items() for k, v in vals.items()}


def _read_case(run_dir: Path, problems: list[str]):
    cj = run_dir / "case.json"
    if not cj.is_file():
        return None, None
    from ..config import read_case_json

    try:
        return read_case_json(cj)
    except ReadError as err:
        problems.append(f"{err} (case parameters unknown; the outputs are still read)")
        return None, None


def _inflow_axis(case) -> tuple[float, float, float]:
    a = case.flow.angle_of_attack_rad
    return (math.sin(a), 0.0, math.cos(a))


def read_run(path: str | os.PathLike, *, unit_system: str | None = None,
             axis: Sequence[float] | None = None, parts: Sequence[int | str] | None = None,
             resolution: int = DEFAULT_RESOLUTION,
             progress: Callable[[int, int], None] | None = None) -> RunResult:
    """Read one run directory (LS-DYNA or embedded model) into a :class:`RunResult`.

    Parameters
    ----------
    path : path-like
        The run directory (a file inside it is accepted too).
    unit_system : str, optional
        The deck's unit system when ``case.json`` does not say (``kg-m-s``, ``t-mm-s``,
        ``kg-mm-ms``, ...); overrides ``case.json`` when given.
    axis : sequence of 3 float, optional
        Free-stream direction for the projected area; from the case's angle of attack by
        default, +Z without a case.
    parts : sequence of int or str, optional
        Canopy part ids or titles in the d3plot (by default from ``case.json`` or the part
        titles).
    resolution : int, default: DEFAULT_RESOLUTION
        Projected-area raster: pixels across 0.7 D0 (the open canopy) when the case is
        known, else across the largest extent of each chunk of d3plot states.
    progress : callable, optional
        ``progress(done, total)`` over the d3plot states.

    Returns
    -------
    RunResult

    Raises
    ------
    ReadError
        The directory does not exist or holds no LS-DYNA or embedded results.

    Examples
    --------
    >>> from parafsi.postprocess import read_run          # doctest: +SKIP
    >>> run = read_run("sweep/paper_dgb_im")               # doctest: +SKIP
    >>> run.status, run.force_source                       # doctest: +SKIP
    """
    p = Path(path)
    run_dir = p if p.is_dir() else p.parent
    if not run_dir.is_dir():
        raise ReadError(f"{str(p)!r}: no such run directory.")
    files = detect_files(run_dir)
    problems: list[str] = []
    case, _doc = _read_case(run_dir, problems)
    if "embedded" in files:
        return _read_embedded(run_dir, case, problems)
    if not (set(files) - {"embedded"}):
        raise ReadError(f"{run_dir}: no LS-DYNA or embedded-model results (looked for "
                        "d3plot, binout, the ASCII databases "
                        f"{', '.join(sorted(ASCII_FORMATS))}, d3hsp/messag/stdout and "
                        f"{NATIVE_RESULT}).")
    return _read_lsdyna(run_dir, files, case, _doc or {}, problems, unit_system=unit_system,
                        axis=axis, parts=parts, resolution=resolution, progress=progress)


def _read_embedded(run_dir: Path, case, problems: list[str]) -> RunResult:
    doc, cols = read_native(run_dir)
    t = cols.get("time_s", np.zeros(0))
    src = f"{run_dir.name}/embedded_history.csv"
    model = doc.get("model", {}).get("name", "embedded model")
    series: dict[str, Series] = {}
    for name, values in cols.items():
        if name == "time_s":
            continue
        series[name] = make_series(t, t, values, f"{src}: {name} ({model})")
    missing = []
    if case is None:
        missing.append("case.json (speed, density, D0, payload): no coefficients or mass "
                       "ratio")
    status = doc["status"]
    if status == "error" or not t.size:
        missing.append("usable history (the embedded model ended in error)" if status ==
                       "error" else "history rows")
    end = doc.get("end_time_s")
    return RunResult(
        run_dir=run_dir, case_id=str(doc.get("case_id") or (case.case_id if case else
                                                               run_dir.name)),
        case=case, parameters=_flat(case) if case else {}, source="embedded",
        status=status, message=str(doc.get("message", "")), time_s=t, series=series,
        force_source=f"{src}: opening_force_n ({model}, source embedded)" if t.size else "",
        unit_system="SI", unit_system_source="native SI",
        axis=_inflow_axis(case) if case else (0.0, 0.0, 1.0),
        moment_reference="confluence point" if "canopy_moment_y_n_m" in cols else "",
        termination_time_s=float(end) if isinstance(end, (int, float)) else None,
        last_time_s=float(t[-1]) if t.size else None,
        files={"embedded": str(run_dir / NATIVE_RESULT)}, problems=tuple(problems),
        missing=tuple(missing))


def _units(unit_system: str | None, doc: dict, notes: list[str]):
    if unit_system is not None:
        return get_unit_system(unit_system), "user"
    name = doc.get("unit_system")
    if name:
        if name not in UNIT_SYSTEMS:
            raise ParameterError(f"case.json: unit_system {name!r} is not one parafsi reads; "
                                 f"choose one of: {', '.join(UNIT_SYSTEMS)}.")
        return UNIT_SYSTEMS[name], "case.json"
    notes.append(f"unit system not declared (no case.json): {_DEFAULT_UNITS} assumed; "
                 "pass unit_system (--unit-system) if the deck used another")
    return UNIT_SYSTEMS[_DEFAULT_UNITS], "assumed"


def _read_histories(run_dir: Path, files: dict[str, list[Path]], units, problems: list[str],
                    notes: list[str], oddities: list[str], read: dict[str, str]
                    ) -> dict[str, TimeHistory]:
    out: dict[str, TimeHistory] = {}
    if "binout" in files:
        group = [f for f in files["binout"] if is_lsda(f)]
        bad = [f for f in files["binout"] if f not in group]
        for f in bad:
            problems.append(f"{f}: not a binout (no LSDA header); skipped.")
        if group:
            try:
                for name, h in read_binout(group).items():
                    out[name] = h.to_si(units)
                    read[name] = f"{group[0].name} ({len(group)} binout file(s))"
            except ReadError as err:
                problems.append(str(err))
    for name in ASCII_FORMATS:
        for f in files.get(name, []):
            if name in out:
                notes.append(f"{f.name} also present; the binout {name} was used (full "
                             "precision)")
                continue
            try:
                out[name] = read_ascii(f, notes=oddities, warn=False).to_si(units)
                read[name] = f.name
            except ReadError as err:
                problems.append(str(err))
    return out


def _read_lsdyna(run_dir: Path, files: dict[str, list[Path]], case, doc: dict,
                 problems: list[str], *, unit_system, axis, parts, resolution, progress
                 ) -> RunResult:
    notes: list[str] = []       # informational
    oddities: list[str] = []    # assumptions and recoverable file defects: also warned
    missing: list[str] = []
    read: dict[str, str] = {}
    units, units_source = _units(unit_system, doc, oddities)
    tfac = units.factor("time")
    histories = _read_histories(run_dir, files, units, problems, notes, oddities, read)
    end_model = case.run.end_time_s / tfac if case else None
    status = read_status(files.get("log", []), termination_time=end_model) if files.get(
        "log") else None
    if status is not None:
        read["log"] = ", ".join(f.name for f in status.files)
    if axis is None:
        if case is not None:
            axis = _inflow_axis(case)
        else:
            axis = (0.0, 0.0, 1.0)
            notes.append("free-stream direction unknown (no case.json): projected area "
                         "along +Z (pass axis / --axis)")
    ax = np.asarray(axis, dtype=float)
    if ax.shape != (3,) or not np.isfinite(ax).all() or np.linalg.norm(ax) == 0:
        raise ParameterError(f"read_run: 'axis' must be a non-zero 3-vector; got {axis!r}.")
    ax = ax / np.linalg.norm(ax)
    deck = doc.get("deck") if isinstance(doc.get("deck"), dict) else {}
    deck_ids = deck.get("ids") if isinstance(deck.get("ids"), dict) else {}
    force, skipped = find_force(histories, case=case, axis=ax, deck_ids=deck_ids)
    notes.extend(skipped)
    area: AreaHistory | None = None
    if "d3plot" in files:
        case_parts = [int(v) for k, v in deck_ids.items()
                      if k in ("part_disk", "part_band", "part_canopy")] or None
        try:
            pixel = (OPEN_CANOPY_EXTENT_D0 * case.geometry.nominal_diameter_m / resolution
                     if case is not None else None)
            area = d3plot_area(files["d3plot"][0], axis=ax, units=units, parts=parts,
                               case_parts=case_parts, resolution=resolution,
                               pixel_size_m=pixel, progress=progress, notes=oddities,
                               warn=False)
            read["d3plot"] = f"{files['d3plot'][0].name} ({area.part_rule})"
        except ReadError as err:
            problems.append(str(err))
    else:
        missing.append("d3plot (no projected area, fill time, Dp/D0)")
    # time base: the force samples, else the d3plot states
    if force is not None:
        base = force.time_s
    elif area is not None:
        base = area.time_s
    else:
        base = next((h.time for h in histories.values()), np.zeros(0))
    series: dict[str, Series] = {}
    force_source = ""
    moment_reference = ""
    if force is not None:
        force_source = force.source
        series["opening_force_n"] = make_series(base, force.time_s, force.opening_n,
                                                force.source)
        if force.vector_n is not None:
            for k, c in enumerate("xyz"):
                series[f"canopy_force_{c}_n"] = make_series(
                    base, force.time_s, force.vector_n[:, k],
                    f"{force.source}, {c} component")
        else:
            missing.append("force components (the force source gives magnitudes only: no "
                           "C_T, C_N)")
        if force.moment_y_n_m is not None:
            series["canopy_moment_y_n_m"] = make_series(base, force.time_s, force.moment_y_n_m,
                                                        f"{force.source}, y moment")
            moment_reference = force.moment_reference
    else:
        missing.append("usable force history (none of dbfsi, secforc, elout/sbtout/jntforc, "
                       "spcforc, rbdout with a payload mass)")
    if area is not None:
        series["projected_area_m2"] = make_series(
            base, area.time_s, area.area_m2,
            f"{area.path.name}: union of projected shells of parts "
            f"{', '.join(map(str, area.parts))} along ({ax[0]:.3g}, {ax[1]:.3g}, {ax[2]:.3g})")
    rb = histories.get("rbdout")
    if rb is not None and "global_vx" in rb.channels:
        rb_ids = rb.channel("global_vx").ids
        body = int(rb_ids[0]) if rb_ids is not None else 1
        for c in "xyz":
            v = rb.channel(f"global_v{c}").values
            series[f"payload_velocity_{c}_m_s"] = make_series(
                base, rb.time, v[:, 0] if v.ndim == 2 else v,
                f"{rb.path.name}: global_v{c} of rigid body {body}")
    if case is None:
        missing.append("case.json (speed, density, D0, payload): no Cd0, drag area, "
                       "coefficients or mass ratio")
    if status is None:
        st, msg, endt, last = "unknown", "no d3hsp, messag or stdout log in the run directory", (
            case.run.end_time_s if case else None), (float(base[-1]) if base.size else None)
    else:
        st, msg = status.status, status.message
        endt = status.termination_time * tfac if status.termination_time is not None else None
        last = status.last_time * tfac if status.last_time is not None else (
            float(base[-1]) if base.size else None)
    for note in oddities:
        warnings.warn(f"{run_dir.name}: {note}", stacklevel=3)
    return RunResult(
        run_dir=run_dir, case_id=case.case_id if case else run_dir.name, case=case,
        parameters=_flat(case) if case else {},
        # LS-DYNA's layouts written by parafsi's structural solver (solvers.structural)
        source="structural" if (run_dir / "structural_run.json").is_file() else "lsdyna",
        status=st, message=msg,
        time_s=np.asarray(base, dtype=float), series=series, force_source=force_source,
        unit_system=units.name, unit_system_source=units_source,
        axis=(float(ax[0]), float(ax[1]), float(ax[2])), moment_reference=moment_reference,
        termination_time_s=endt, last_time_s=last, histories=histories, files=read,
        problems=tuple(problems), notes=tuple(oddities + notes), missing=tuple(missing),
        area_error_m2=area.error_bound_m2 if area is not None else None)

