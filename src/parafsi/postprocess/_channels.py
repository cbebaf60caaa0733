"""Physical dimension of a time-history channel from its name, for the names no format lists.

Every ASCII format and binout branch names the dimension of the channels it knows
(:data:`parafsi.postprocess.ASCII_FORMATS`). Channels a reader picks up beyond those (binout
carries more variables than the ASCII files: matsum ``total_kinetic_energy``, icvout
``ICV_Volume``, swforc forces, ...) get their dimension from this one ordered table of name
patterns, so they are converted to SI with the rest. A channel that matches no pattern stays
``unknown``: :meth:`TimeHistory.to_si` keeps it in model units under an explicit
``model_units`` flag, never labelled SI.
"""

from __future__ import annotations

import re

__all__ = ["CHANNEL_DIMENSIONS", "dimension_of"]

#: (name pattern, dimension name of :data:`parafsi.postprocess.DIMENSIONS`), first match
#: wins; patterns are matched case-insensitively against the whole channel name with ``_``
#: as the word separator.
CHANNEL_DIMENSIONS: tuple[tuple[str, str], ...] = (
    # identities, counters and flags
    (r"(.*_)?(ids?|cycle|count|number|flag|fail(ure)?|status|state|type|ielem|nip|mat|part|"
     r"element|eltype)(_.*)?", "count"),
    (r"r[xyz]_(displacement|rotation)", "angle"),
    # ratios and strains before the energies/lengths they mention
    (r".*(ratio|strain|eps|percent|fraction|factor|efficiency|dircos).*", "dimensionless"),
    (r".*(time_step|timestep|dt)$|^ts$", "time"),
    (r".*(energy|work|inten|kinen|hgeng|eng)(_.*)?", "energy"),
    # "flow rate" alone may be a volume rate (icvout): left unknown
    (r".*(mass_flow|mass_flow_rate|dm_dt|dmdt|mass_rate|mdot)(_.*)?", "mass_rate"),
    (r".*(moment|torque|torsion|mx|my|mz)(_.*)?", "moment"),
    (r".*(force|reaction|tension|thrust|axial|shear|fx|fy|fz)(_.*)?", "force"),
    (r".*(pressure|pres|stress|sigma)(_.*)?|sig_[xyz]{2}|effsg", "pressure"),
    (r".*(density|rho)(_.*)?", "density"),
    (r".*(temperature|temp|ptmp)(_.*)?", "temperature"),
    (r".*momentum(_.*)?|^[xyz]_mom$", "momentum"),
    (r".*(angular_acceleration|rot_acc).*", "angular_acceleration"),
    (r".*(angular_velocity|rot_vel).*", "angular_velocity"),
    (r".*(acceleration|accel).*", "acceleration"),
    (r".*(velocity|speed|vel)(_.*)?", "velocity"),
    (r".*(rotation|angle|rot)(_.*)?", "angle"),
    (r".*(volume|vol)(_.*)?", "volume"),
    (r".*(area)(_.*)?", "area"),
    (r".*(mass)(_.*)?", "mass"),
    (r".*(displacement|coordinate|centroid|length|slip|pull_out|elongation|gap|"
     r"distance|position|disp)(_.*)?", "length"),
    (r".*(frequency)(_.*)?", "frequency"),
    (r"^time$", "time"),
)
_COMPILED = tuple((re.compile(p, re.I), d) for p, d in CHANNEL_DIMENSIONS)


def dimension_of(name: str) -> str:
    """The dimension of a channel called ``name`` ('unknown' when no pattern matches).

    Parameters
    ----------
    name : str
        Channel name as the reader gives it (``total_kinetic_energy``, ``ICV_Volume``).

    Returns
    -------
    str
        A key of :data:`parafsi.postprocess.DIMENSIONS`.
    """
    key = re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_")
    for pat, dim in _COMPILED:
        if pat.fullmatch(key):
            return dim
    return "unknown"
