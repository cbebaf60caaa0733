"""binout (LSDA) through lasso-python, into the same TimeHistory as the ASCII parsers.

A run may split its binout over several files (``binout``, ``binout0000``, ``binout0001``,
``binout0000%001``, ...); they are opened together as one data set, and only files of that
name family in the run directory are used (never a glob over unrelated runs). The file type
is sniffed from the LSDA header before lasso sees the file, so a text file named binout
gives a clear error instead of lasso's IndexError.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._exceptions import ReadError
from .._lasso import lasso_dyna
from ._ascii import ASCII_FORMATS
from ._channels import dimension_of
from ._history import Channel, TimeHistory

__all__ = ["binout_files", "is_lsda", "read_binout"]

#: File names of one binout set in a run directory.
BINOUT_NAME = re.compile(r"^binout(\d+)?(%\d+)?$")
_META = {"date", "revision", "title", "version", "build_id", "legend", "legend_ids", "ids",
         "side", "element_types", "time", "cycle", "states", "setid", "mtype", "rigidbody",
         "accelerometer", "coordinate_system", "nip", "mat", "mats", "local", "groups",
         "irot", "mat_ids", "mat_counts", "single_sided", "is_transducer", "types",
         "typenames"}
_STATE_DIR = re.compile(r"^d\d{6,8}$")
#: binout variable -> our channel name, where the two differ.
_RENAME = {
    "dbfsi": {"fx": "x_force", "fy": "y_force", "fz": "z_force", "pres": "pressure",
              "gx": "x_force_local", "gy": "y_force_local", "gz": "z_force_local",
              "Ptmp": "temperature", "PDt": "temperature_rate", "mx": "x_moment",
              "my": "y_moment", "mz": "z_moment"},
    "sleout": {"slave": "surfa_energy", "master": "surfb_energy",
               "friction_energy": "frictional_energy", "total_slave": "total_surfa_energy",
               "total_master": "total_surfb_energy",
               "total_friction": "total_frictional_energy"},
    "swforc": {"axial": "axial_force", "shear": "shear_force"},
    "ncforc": {"x": "x_coordinate", "y": "y_coordinate", "z": "z_coordinate"},
    "bndout": {"xforce": "x_force", "yforce": "y_force", "zforce": "z_force",
               "xmoment": "x_moment", "ymoment": "y_moment", "zmoment": "z_moment",
               "xtotal": "x_total", "ytotal": "y_total", "ztotal": "z_total",
               "etotal": "e_total"},
    "nodfor": {"xforce": "x_force", "yforce": "y_force", "zforce": "z_force",
               "xtotal": "x_total", "ytotal": "y_total", "ztotal": "z_total",
               "etotal": "e_total", "xlocal": "x_local", "ylocal": "y_local",
               "zlocal": "z_local"},
}
#: channel name prefix -> metadata variable holding its ids (branches with several id sets).
_ID_VARS = {
    "sbtout": {"belt_": "belt_ids", "ring_": "slipring_ids", "retractor_": "retractor_ids"},
    "abstat": {"blocked_area": "mat_ids", "unblocked_area": "mat_ids"},
    "spcforc": {"x_force": "force_ids", "y_force": "force_ids", "z_force": "force_ids",
                "x_moment": "moment_ids", "y_moment": "moment_ids", "z_moment": "moment_ids"},
}
#: deforc channel of a translational element -> its name for a rotational one (irot != 0).
_DEFORC_ROT = {"x_force": "x_moment", "y_force": "y_moment", "z_force": "z_moment",
               "resultant_force": "resultant_moment", "displacement": "rotation"}
#: binout branch path -> ASCII format holding the dimensions of its channels.
_ASCII_EQUIVALENT = {"elout/beam": "elout", "jntforc/joints": "jntforc"}


def is_lsda(path: str | os.PathLike) -> bool:
    """True when the file starts with an LSDA (binout) header."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(8)
    except OSError:
        return False
    return (len(head) == 8 and head[0] >= 8 and head[1] in (4, 8) and head[2] in (4, 8)
            and head[3] in (1, 2, 4, 8) and head[4] in (1, 2, 4, 8))


def binout_files(directory: str | os.PathLike) -> list[Path]:
    """The binout set of a run directory, in name order (empty when there is none)."""
    d = Path(directory)
    return sorted(p for p in d.iterdir() if p.is_file() and BINOUT_NAME.match(p.name))


def _open(files: Sequence[Path]):
    Binout = lasso_dyna().Binout
    from lasso.dyna.lsda_py3 import Lsda

    for f in files:
        if f.stat().st_size == 0:
            raise ReadError(f"{f}: empty file (0 bytes); not a binout.")
        if not is_lsda(f):
            raise ReadError(f"{f}: not a binout (no LSDA header in the first 8 bytes).")
    b = Binout.__new__(Binout)
    b.filelist = [str(f) for f in files]
    try:
        b.lsda = Lsda(b.filelist, "r")
    except Exception as err:  # lasso raises IndexError/struct.error on broken files
        raise ReadError(f"{files[0]}: broken binout ({type(err).__name__}: {err}).") from err
    b.lsda_root = b.lsda.root
    return b


def _dims(branch: str) -> dict[str, str]:
    fmt = ASCII_FORMATS.get(_ASCII_EQUIVALENT.get(branch, branch.split("/")[0]))
    out: dict[str, str] = {}
    if fmt is not None:
        for name, dim, *_ in fmt.fields.values():
            for n, d in zip(name.split(","), (dim.split(",") * 6)[: len(name.split(","))],
                            strict=True):
                out[n] = d
                for side in ("surfa_", "surfb_"):
                    out[side + n] = d
    return out


def read_binout(paths: str | os.PathLike | Sequence[str | os.PathLike], *,
                branches: Sequence[str] | None = None) -> dict[str, TimeHistory]:
    """Read binout branches into TimeHistory objects (model units).

    Parameters
    ----------
    paths : path-like or sequence of path-like
        One binout file, several files of one set, or a run directory (its binout set).
    branches : sequence of str, optional
        Top-level branches to read (``glstat``, ``secforc``, ...); all by default.

    Returns
    -------
    dict of str to TimeHistory
        By branch (``elout/beam`` becomes ``elout``, other sub-branches keep their path).
    """
    if isinstance(paths, (str, os.PathLike)):
        p = Path(paths)
        files = binout_files(p) if p.is_dir() else [p]
    else:
        files = [Path(x) for x in paths]
    if not files:
        raise ReadError(f"{paths}: no binout files.")
    b = _open(files)
    out: dict[str, TimeHistory] = {}
    try:
        top = b.read()
    except Exception as err:
        raise ReadError(f"{files[0]}: cannot list binout branches ({err}).") from err
    for branch in top:
        if branches is not None and branch not in branches:
            continue
        for path, hist in _read_branch(b, (branch,), files[0]):
            key = "elout" if path == "elout/beam" else (
                "jntforc" if path == "jntforc/joints" else path)
            out[key] = hist
    return out


def _read_branch(b, path: tuple[str, ...], first: Path):
    try:
        names = b.read(*path)
    except Exception as err:
        raise ReadError(f"{first}: cannot read binout branch {'/'.join(path)} ({err}).") from err
    if not isinstance(names, list):
        return
    if "time" not in names:
        for sub in names:
            if _STATE_DIR.match(sub):
                continue
            try:
                inner = b.read(*path, sub)
            except Exception:
                continue
            if isinstance(inner, list):
                yield from _read_branch(b, (*path, sub), first)
        return
    branch = "/".join(path)
    top = path[0]
    time = np.asarray(b.read(*path, "time"), dtype=float).reshape(-1)
    n = time.shape[0]
    meta_vals: dict[str, object] = {}
    for name in names:
        if name in _META or name.endswith("_ids"):
            try:
                meta_vals[name] = b.read(*path, name)
            except Exception:
                continue
    ids = np.asarray(meta_vals.get("ids", []), dtype=np.int64).reshape(-1)
    dims = _dims(branch)
    rename = _RENAME.get(top, {})
    channels: dict[str, Channel] = {}
    side = np.asarray(meta_vals.get("side", []), dtype=np.int64).reshape(-1)
    irot = np.asarray(meta_vals.get("irot", []), dtype=np.int64).reshape(-1)
    for name in names:
        if name in _META or name.endswith("_ids"):
            continue
        try:
            arr = b.read(*path, name)
        except Exception:
            continue
        if not isinstance(arr, np.ndarray) or arr.dtype.kind not in "fiu" or arr.shape[:1] != (n,):
            continue
        arr = arr.astype(float)
        cname = rename.get(name, name)
        col_ids = ids
        for prefix, var in _ID_VARS.get(top, {}).items():
            if cname.startswith(prefix) and var in meta_vals:
                col_ids = np.asarray(meta_vals[var], dtype=np.int64).reshape(-1)
        if arr.ndim == 1 and col_ids.size == 1:
            arr = arr[:, None]
        dim = dims.get(cname) or dimension_of(cname)
        if arr.ndim == 1:
            channels[cname] = Channel(values=arr, ids=None, dimension=dim)
        elif top == "deforc" and irot.size == arr.shape[1] and irot.any() and \
                cname in _DEFORC_ROT:
            # a rotational spring/damper writes its moment and rotation into the same
            # arrays: split them by the irot flag (the ASCII file prints them under
            # x-moment ... relative rotation)
            cid = col_ids if col_ids.size == arr.shape[1] else np.arange(
                1, arr.shape[1] + 1, dtype=np.int64)
            for mask, name in ((irot == 0, cname), (irot != 0, _DEFORC_ROT[cname])):
                if mask.any():
                    channels[name] = Channel(values=arr[:, mask], ids=cid[mask],
                                             dimension=dims.get(name) or dimension_of(name))
        elif top == "rcforc" and side.size == arr.shape[1]:
            for s, label in ((0, "surfa_"), (1, "surfb_")):
                mask = side == s
                if mask.any():
                    channels[label + cname] = Channel(values=arr[:, mask], ids=ids[mask],
                                                      dimension=dims.get(label + cname, dim))
        else:
            if col_ids.size != arr.shape[1]:
                col_ids = np.arange(1, arr.shape[1] + 1, dtype=np.int64)
            channels[cname] = Channel(values=arr, ids=col_ids, dimension=dim)
    legend: dict[int, str] = {}
    if "legend" in meta_vals and "legend_ids" in meta_vals:
        text = str(meta_vals["legend"])
        lids = np.asarray(meta_vals["legend_ids"]).reshape(-1)
        width = len(text) // max(len(lids), 1) if len(lids) else 0
        for k, lid in enumerate(lids):
            legend[int(lid)] = text[k * width:(k + 1) * width].strip() if width else ""
    meta: dict[str, object] = {"branch": branch, "files": [str(first)]}
    frames = _frames(meta_vals, ids)
    if frames:
        meta["frames"] = frames
    hist = TimeHistory(file_type=top if branch not in ("elout/beam", "jntforc/joints")
                       else _ASCII_EQUIVALENT[branch], path=first, backend="binout",
                       time=time, channels=channels, legend=legend,
                       title=str(meta_vals.get("title", "")).strip(),
                       version=str(meta_vals.get("version", "")).strip(),
                       meta=meta)
    yield branch, hist


#: binout metadata of a local output frame per entity -> the ASCII file's frame label.
_FRAME_VARS = (("rigidbody", "rb ID"), ("accelerometer", "ac ID"),
               ("coordinate_system", "cs ID"))


def _frames(meta_vals: dict[str, object], ids: np.ndarray) -> dict[int, str]:
    """Entity id -> frame label (``rb ID = 5``) for entities written in a local frame."""
    out: dict[int, str] = {}
    for var, label in _FRAME_VARS:
        if var not in meta_vals:
            continue
        vals = np.asarray(meta_vals[var]).reshape(-1)
        if vals.size != ids.size or vals.dtype.kind not in "iuf":
            continue
        for i, v in zip(ids, vals, strict=True):
            if int(v) != 0 and int(i) not in out:
                out[int(i)] = f"{label} = {int(v)}"
    return out
