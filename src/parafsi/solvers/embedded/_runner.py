"""Run the embedded model in a case directory and write its native results (the I/O edge).

Files (docs/formats.md, "Embedded-model run directory"): ``embedded_history.csv`` then
``embedded_result.json``, both atomically; the JSON is written last, so a run directory with
a JSON of status ``normal`` always has the matching history. A failed case gets a JSON with
``status: "error"`` and the reason (and the partial history when the integrator got some way).
"""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from ... import __version__
from ..._exceptions import ParafsiError
from ..._io import atomic_open, atomic_write_json
from ...config import read_case_json
from .._cases import CaseOutcome
from .._parallel import case_backend_run
from .._registry import Backend, register_backend
from ._model import MODEL_NAME, MODEL_VERSION, InflationHistory, InflationModelError, simulate
from ._params import EmbeddedSettings, InflationParameters

__all__ = ["HISTORY_FILE", "RESULT_FILE", "history_columns", "run_case", "write_result"]

#: File names of the native results in a run directory.
RESULT_FILE = "embedded_result.json"
HISTORY_FILE = "embedded_history.csv"
_FORMAT = "parafsi-embedded"
_FORMAT_VERSION = 1
#: The value of ``source`` in every embedded result.
SOURCE = "embedded"

_AIR_RELATIVE = ("relative to the undisturbed air, deck axes (the system starts at -V u); "
                 "add V u for the velocity in a frame where the air flows in at V u")


def history_columns(h: InflationHistory) -> dict[str, tuple[np.ndarray, str, str]]:
    """CSV column name -> (values, unit, description), in the documented order.

    Parameters
    ----------
    h : InflationHistory
        The integrated history; the payload velocity columns appear only when it has one
        (finite-mass runs).
    """
    f, v = h.canopy_force_n, h.payload_velocity_m_s
    cols: dict[str, tuple[np.ndarray, str, str]] = {
        "time_s": (h.time_s, "s", "time from line stretch"),
        "opening_force_n": (h.opening_force_n, "N",
                            "magnitude of the total line force at the confluence point"),
        "canopy_force_x_n": (f[:, 0], "N", "fluid force on the canopy incl. the added-mass "
                                           "reaction, deck X (lateral, plane of the angle "
                                           "of attack)"),
        "canopy_force_y_n": (f[:, 1], "N", "fluid force on the canopy, deck Y"),
        "canopy_force_z_n": (f[:, 2], "N", "fluid force on the canopy, deck Z (axial, "
                                           "toward the apex)"),
        "projected_area_m2": (h.projected_area_m2, "m2",
                              "canopy area projected on the plane normal to the inflow"),
        "drag_area_m2": (h.drag_area_m2, "m2", "quasi-steady drag area: force along the "
                                               "inflow / q, added-mass force excluded"),
    }
    if v is not None:
        for i, axis in enumerate("xyz"):
            cols[f"payload_velocity_{axis}_m_s"] = (
                v[:, i], "m/s", f"payload velocity {axis.upper()}, {_AIR_RELATIVE}")
    cols["canopy_moment_y_n_m"] = (
        h.canopy_moment_y_n_m, "N m", "moment of the canopy force about the confluence "
                                      "point, deck Y (> 0 turns the axis toward +X)")
    return cols


def _write_history(directory: Path, h: InflationHistory) -> dict[str, dict[str, str]]:
    cols = history_columns(h)
    table = np.column_stack([c[0] for c in cols.values()])
    with atomic_open(directory / HISTORY_FILE) as fh:
        fh.write(",".join(cols) + "\n")
        # 10 significant digits: the CSV round trip is exact to 1e-10 relative
        np.savetxt(fh, table, fmt="%.10g", delimiter=",")
    return {name: {"unit": unit, "description": text}
            for name, (_, unit, text) in cols.items()}


def write_result(directory: str | os.PathLike, *, case_id: str, status: str, message: str,
                 history: InflationHistory | None, model_parameters: dict[str, Any]
                 ) -> Path:
    """Write the native result files of one run into ``directory``; return the JSON path.

    The old JSON is removed first and written last, so a crash in between never leaves a
    ``normal`` JSON next to a history of another run. Without ``history`` any old history
    file is removed.

    Parameters
    ----------
    directory : path
        The run (case) directory; it must exist.
    case_id : str
        Case identifier written to the JSON.
    status : {"normal", "error"}
        How the run ended.
    message : str
        Integrator message, or the reason of the failure.
    history : InflationHistory or None
        The (possibly partial) history to write as ``embedded_history.csv``; None or an
        empty history writes none and removes an old one.
    model_parameters : dict
        Model parameters and integrator settings of the run, stored under
        ``model.parameters`` in the JSON (empty when the case could not be read).
    """
    d = Path(directory)
    with contextlib.suppress(FileNotFoundError):
        (d / RESULT_FILE).unlink()
    if history is not None and history.time_s.size:
        columns = _write_history(d, history)
        end_time = history.end_time_s
    else:
        with contextlib.suppress(FileNotFoundError):
            (d / HISTORY_FILE).unlink()
        columns, end_time = {}, 0.0
    doc = {
        "format": _FORMAT,
        "format_version": _FORMAT_VERSION,
        "parafsi_version": __version__,
        "source": SOURCE,
        "case_id": case_id,
        "status": status,
        "message": message,
        "end_time_s": end_time,
        "model": {"name": f"{MODEL_NAME} v{MODEL_VERSION}", "parameters": model_parameters},
        "columns": columns,
    }
    return atomic_write_json(d / RESULT_FILE, doc)


def _peak(h: InflationHistory | None) -> tuple[float | None, float | None]:
    if h is None or not h.time_s.size:
        return None, None
    i = int(np.argmax(h.opening_force_n))
    return float(h.opening_force_n[i]), float(h.time_s[i])


def run_case(directory: str | os.PathLike, settings: EmbeddedSettings | None = None
             ) -> CaseOutcome:
    """Run the embedded model for the case in ``directory`` and write its results there.

    Never raises for a bad case: reading, parameter and integration errors become an
    ``error`` result (file and outcome) with the reason; only a failure to write the result
    file itself raises :class:`~parafsi.WriteError`.

    Parameters
    ----------
    directory : path
        The case directory holding ``case.json``; the result files are written there.
    settings : EmbeddedSettings, optional
        Integrator settings (method, tolerances, step limit); default:
        ``EmbeddedSettings()``.
    """
    d = Path(directory)
    s = settings or EmbeddedSettings()
    t0 = time.perf_counter()
    case_id, history, params_doc = d.name, None, {}
    try:
        cfg, doc = read_case_json(d)
        case_id = str(doc.get("case_id") or cfg.case_id)
        params = InflationParameters.from_case(cfg)
        params_doc = {**params.to_dict(), "integrator_method": s.method,
                      "integrator_rtol": s.rtol, "integrator_atol": s.atol,
                      "integrator_max_step_fraction": s.max_step_fraction}
        history = simulate(params, end_time_s=cfg.run.end_time_s,
                           interval_s=cfg.run.history_interval_s, settings=s)
        status, message = "normal", history.message
    except InflationModelError as err:
        history, status, message = err.history, "error", str(err)
    except ParafsiError as err:
        status, message = "error", str(err)
    except Exception as err:  # a bug must not stop the other cases of a sweep; say so
        status, message = "error", f"internal error ({type(err).__name__}): {err}"
    write_result(d, case_id=case_id, status=status, message=message, history=history,
                 model_parameters=params_doc)
    peak, t_peak = _peak(history)
    return CaseOutcome(case_id=case_id, directory=d, status=status, message=message,
                       wall_time_s=time.perf_counter() - t0, peak_force_n=peak,
                       peak_time_s=t_peak)


register_backend(Backend(name="embedded", source=SOURCE,
                         run=case_backend_run("embedded", run_case),
                         description="semi-empirical inflation model (no licence needed; "
                                     "results carry source = embedded)"))
