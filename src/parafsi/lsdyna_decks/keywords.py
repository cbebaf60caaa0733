"""Keyword definitions: control, parts, sections, materials, EOS, ALE, coupling, contact,
boundary conditions, loads and output requests.

Each keyword is a frozen dataclass (its values) plus its card schema (class attributes) and
nothing else; :meth:`~._base.Keyword.render` writes every one of them. Field order and
column layout follow the LS-DYNA Keyword User's Manual (R8 onwards) as carried by PyDyna's
generated keyword classes (ansys-dyna-core, ``keyword_classes/auto/<group>/<name>.py``);
``../shared/reference/lsdyna_decks.md`` sections 2.1-2.9 summarise them. Blank (None) means
"LS-DYNA's default". Values are in the deck's unit system; the builders convert.

The bulk tables (*NODE, *ELEMENT_*, sets, curves, reference geometry) are in
:mod:`parafsi.lsdyna_decks.tables`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .._exceptions import ParameterError
from ._base import Keyword, Record
from .fields import Card, Field, IdList, RefBy, Repeat, When

__all__ = [
    "AleMultiMaterialGroup",
    "AleReferenceSystemGroup",
    "AmmgEntry",
    "BoundaryAmbientEos",
    "BoundaryNonReflecting",
    "BoundaryPrescribedMotionSet",
    "BoundarySpcSet",
    "ClisVent",
    "ConstrainedExtraNodesSet",
    "ConstrainedLagrangeInSolid",
    "ContactAutomaticSingleSurface",
    "ControlAle",
    "ControlBulkViscosity",
    "ControlEnergy",
    "ControlMppDecompositionDistributeAleElements",
    "ControlShell",
    "ControlTermination",
    "ControlTimestep",
    "DampingPartStiffness",
    "DatabaseBinaryD3dump",
    "DatabaseBinaryD3part",
    "DatabaseBinaryD3plot",
    "DatabaseCrossSectionSet",
    "DatabaseElout",
    "DatabaseFsi",
    "DatabaseGlstat",
    "DatabaseHistoryBeamSet",
    "DatabaseHistoryNode",
    "DatabaseMatsum",
    "DatabaseNodout",
    "DatabaseRbdout",
    "DatabaseSbtout",
    "DatabaseSecforc",
    "DatabaseSpcforc",
    "EosLinearPolynomial",
    "FsiSurface",
    "Hourglass",
    "InitialVelocityGeneration",
    "InitialVolumeFractionGeometry",
    "LoadBodyParts",
    "LoadBodyX",
    "LoadBodyZ",
    "MatCableDiscreteBeam",
    "MatFabric",
    "MatNull",
    "MatRigid",
    "MatSeatbelt",
    "Part",
    "PartInertia",
    "SectionBeam",
    "SectionSeatbelt",
    "SectionShell",
    "SectionSolid",
    "VolumeFractionContainer",
]


def _i(name: str, **kw) -> Field:
    return Field(name, int, **kw)


def _f(name: str, **kw) -> Field:
    return Field(name, float, **kw)


def _s(name: str, width: int, **kw) -> Field:
    return Field(name, str, width, **kw)


#: An unused column (always blank).
_U = Field("_", float)
#: Set/part type selectors shared by several keywords (manual: 0 = set, 1 = single id).
_PART_OR_SET = {0: "part_set", 1: "part"}

# --- control ---------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlTermination(Keyword):
    """*CONTROL_TERMINATION: end time; NOSOL = 1 stops after initialisation."""

    keyword: ClassVar[str] = "*CONTROL_TERMINATION"
    cards: ClassVar = (Card((_f("endtim"), _i("endcyc"), _f("dtmin"), _f("endeng"),
                             _f("endmas", zero_default=1e8), _i("nosol"))),)
    endtim: float
    endcyc: int | None = None
    dtmin: float | None = None
    endeng: float | None = None
    endmas: float | None = None
    nosol: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlTimestep(Keyword):
    """*CONTROL_TIMESTEP: time-step scale factor TSSFAC, mass scaling DT2MS."""

    keyword: ClassVar[str] = "*CONTROL_TIMESTEP"
    cards: ClassVar = (
        Card((_f("dtinit"), _f("tssfac", zero_default=0.9), _i("isdo"), _f("tslimt"), _f("dt2ms"),
              _i("lctm", ref="curve"), _i("erode"), _i("ms1st"))),
    )
    dtinit: float | None = None
    tssfac: float | None = None
    isdo: int | None = None
    tslimt: float | None = None
    dt2ms: float | None = None
    lctm: int | None = None
    erode: int | None = None
    ms1st: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlAle(Keyword):
    """*CONTROL_ALE: advection (METH 2 = van Leer + half-index shift), reference pressure
    PREF, coupling frequency and MPP options (manual; reference section 2.1)."""

    keyword: ClassVar[str] = "*CONTROL_ALE"
    cards: ClassVar = (
        Card((_i("dct", zero_default=1), _i("nadv", zero_default=1), _i("meth", zero_default=2),
              _f("afac"), _f("bfac"), _f("cfac"),
              _f("dfac"), _f("efac"))),
        Card((_f("start"), _f("end", zero_default=1e20), _f("aafac", zero_default=1.0),
              _f("vfact", zero_default=1e-6), _i("prit"), _i("ebc"),
              _f("pref"), _i("nsidebc", ref="node_set"))),
        Card((_i("ncpl", zero_default=1), _i("nbkt", zero_default=50), _i("imascl"),
              _f("checkr"), _f("beamin"), _i("mmgpref"),
              _f("pdifmx"), _f("dtmufac"))),
        Card((_i("optimpp"), _i("ialedr"), _i("bndflx"), _f("minmas", zero_default=1e-5)),
             when=When("optimpp", "any_given", ("optimpp", "ialedr", "bndflx", "minmas"))),
    )
    dct: int | None = None
    nadv: int | None = None
    meth: int | None = None
    afac: float | None = None
    bfac: float | None = None
    cfac: float | None = None
    dfac: float | None = None
    efac: float | None = None
    start: float | None = None
    end: float | None = None
    aafac: float | None = None
    vfact: float | None = None
    prit: int | None = None
    ebc: int | None = None
    pref: float | None = None
    nsidebc: int | None = None
    ncpl: int | None = None
    nbkt: int | None = None
    imascl: int | None = None
    checkr: float | None = None
    beamin: float | None = None
    mmgpref: int | None = None
    pdifmx: float | None = None
    dtmufac: float | None = None
    optimpp: int | None = None
    ialedr: int | None = None
    bndflx: int | None = None
    minmas: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlEnergy(Keyword):
    """*CONTROL_ENERGY: which energies enter the glstat balance (2 = computed)."""

    keyword: ClassVar[str] = "*CONTROL_ENERGY"
    cards: ClassVar = (Card((_i("hgen", zero_default=1), _i("rwen", zero_default=2),
                             _i("slnten", zero_default=1), _i("rylen", zero_default=1),
                             _i("irgen", zero_default=2),
                             _i("maten", zero_default=1), _i("drlen", zero_default=1),
                             _i("disen", zero_default=1))),)
    hgen: int | None = None
    rwen: int | None = None
    slnten: int | None = None
    rylen: int | None = None
    irgen: int | None = None
    maten: int | None = None
    drlen: int | None = None
    disen: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlShell(Keyword):
    """*CONTROL_SHELL card 1 (ESORT = 1 treats degenerate quads as C0 triangles)."""

    keyword: ClassVar[str] = "*CONTROL_SHELL"
    cards: ClassVar = (Card((_f("wrpang", zero_default=20.0), _i("esort"),
                             _i("irnxx", zero_default=-1), _i("istupd"),
                             _i("theory", zero_default=2), _i("bwc", zero_default=2),
                             _i("miter", zero_default=1), _i("proj"))),)
    wrpang: float | None = None
    esort: int | None = None
    irnxx: int | None = None
    istupd: int | None = None
    theory: int | None = None
    bwc: int | None = None
    miter: int | None = None
    proj: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlMppDecompositionDistributeAleElements(Keyword):
    """*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS: spread the ALE elements over all
    MPP ranks when a structure sits inside the ALE mesh (no data card)."""

    keyword: ClassVar[str] = "*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS"
    cards: ClassVar = (Card((_i("overlap"),), when=When("overlap", "given")),)
    overlap: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ControlBulkViscosity(Keyword):
    """*CONTROL_BULK_VISCOSITY: quadratic Q1 and linear Q2 artificial bulk viscosity of the
    solids (TYPE 1 standard; BTYPE for beams)."""

    keyword: ClassVar[str] = "*CONTROL_BULK_VISCOSITY"
    cards: ClassVar = (Card((_f("q1", zero_default=1.5), _f("q2", zero_default=0.06),
                             _i("type", zero_default=1), _i("btype"), _i("tstype"))),)
    q1: float | None = None
    q2: float | None = None
    type: int | None = None
    btype: int | None = None
    tstype: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class Hourglass(Keyword):
    """*HOURGLASS: hourglass control set HGID (a part points to it with HGID); IHQ type,
    QM coefficient, and the part-level bulk-viscosity Q1/Q2."""

    keyword: ClassVar[str] = "*HOURGLASS"
    cards: ClassVar = (Card((_i("hgid", defines="hourglass"), _i("ihq"),
                             _f("qm", zero_default=0.1), _i("ibq"),
                             _f("q1", zero_default=1.5), _f("q2", zero_default=0.06),
                             _f("qb", label="qb/vdc", zero_default=0.1),
                             _f("qw", zero_default=0.1))),)
    hgid: int
    ihq: int | None = None
    qm: float | None = None
    ibq: int | None = None
    q1: float | None = None
    q2: float | None = None
    qb: float | None = None
    qw: float | None = None


# --- parts and sections ----------------------------------------------------------------------

_PART_CARD = Card((_i("pid", defines="part"), _i("secid", ref="section"),
                   _i("mid", ref="material"), _i("eosid", ref="eos"),
                   _i("hgid", ref="hourglass"), _i("grav"), _i("adpopt"),
                   _i("tmid", ref="material")))


@dataclass(frozen=True, kw_only=True, slots=True)
class Part(Keyword):
    """*PART: heading, then PID SECID MID EOSID HGID GRAV ADPOPT TMID."""

    keyword: ClassVar[str] = "*PART"
    cards: ClassVar = (Card((_s("heading", 70),)), _PART_CARD)
    heading: str = ""
    pid: int
    secid: int
    mid: int
    eosid: int | None = None
    hgid: int | None = None
    grav: int | None = None
    adpopt: int | None = None
    tmid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class PartInertia(Keyword):
    """*PART_INERTIA: a rigid part with prescribed mass TM, centre of mass, inertia tensor
    about it and initial translational/rotational velocity."""

    keyword: ClassVar[str] = "*PART_INERTIA"
    cards: ClassVar = (
        Card((_s("heading", 70),)),
        _PART_CARD,
        Card((_f("xc"), _f("yc"), _f("zc"), _f("tm"), _i("ircs"),
              _i("nodeid", ref="node"))),
        Card((_f("ixx"), _f("ixy"), _f("ixz"), _f("iyy"), _f("iyz"), _f("izz"))),
        Card((_f("vtx"), _f("vty"), _f("vtz"), _f("vrx"), _f("vry"), _f("vrz"))),
        Card((_f("xl"), _f("yl"), _f("zl"), _f("xlip"), _f("ylip"), _f("zlip"),
              _i("cid")), when=When("ircs", "==", 1)),
    )
    heading: str = ""
    pid: int
    secid: int
    mid: int
    eosid: int | None = None
    hgid: int | None = None
    grav: int | None = None
    adpopt: int | None = None
    tmid: int | None = None
    xc: float | None = None
    yc: float | None = None
    zc: float | None = None
    tm: float
    ircs: int | None = None
    nodeid: int | None = None
    ixx: float
    ixy: float | None = None
    ixz: float | None = None
    iyy: float
    iyz: float | None = None
    izz: float
    vtx: float | None = None
    vty: float | None = None
    vtz: float | None = None
    vrx: float | None = None
    vry: float | None = None
    vrz: float | None = None
    xl: float | None = None
    yl: float | None = None
    zl: float | None = None
    xlip: float | None = None
    ylip: float | None = None
    zlip: float | None = None
    cid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class SectionShell(Keyword):
    """*SECTION_SHELL (ELFORM 9 = fully integrated Belytschko-Tsay membrane)."""

    keyword: ClassVar[str] = "*SECTION_SHELL"
    cards: ClassVar = (
        Card((_i("secid", defines="section"), _i("elform", zero_default=2),
              _f("shrf", zero_default=1.0), _i("nip", zero_default=2),
              _f("propt", zero_default=1.0), _i("qr_irid", label="qr/irid"), _i("icomp"),
              _i("setyp", zero_default=1))),
        Card((_f("t1"), _f("t2"), _f("t3"), _f("t4"), _f("nloc"), _f("marea"), _f("idof"),
              _i("edgset"))),
    )
    secid: int
    elform: int | None = None
    shrf: float | None = None
    nip: int | None = None
    propt: float | None = None
    qr_irid: int | None = None
    icomp: int | None = None
    setyp: int | None = None
    t1: float
    t2: float | None = None
    t3: float | None = None
    t4: float | None = None
    nloc: float | None = None
    marea: float | None = None
    idof: float | None = None
    edgset: int | None = None

    def __post_init__(self) -> None:
        if self.elform in {101, 102, 103, 104, 105} or self.icomp == 1:
            raise ParameterError(f"SectionShell {self.secid}: user elements (ELFORM 101-105) "
                                 "and ICOMP = 1 need cards parafsi does not write.")


@dataclass(frozen=True, kw_only=True, slots=True)
class SectionBeam(Keyword):
    """*SECTION_BEAM; card 2 depends on ELFORM (6: discrete beam/cable VOL INER CID CA OFFSET
    ...; 3: truss A RAMPT STRESS; 1/11: TS1 TS2 TT1 TT2; 2/12/13: A ISS ITT J SA IST)."""

    keyword: ClassVar[str] = "*SECTION_BEAM"
    cards: ClassVar = (
        Card((_i("secid", defines="section"), _i("elform", zero_default=1),
              _f("shrf", zero_default=1.0),
              _i("qr_irid", zero_default=2, label="qr/irid"), _i("cst"), _f("scoor"), _f("nsm"),
              _i("naupd"))),
        Card((_f("ts1"), _f("ts2"), _f("tt1"), _f("tt2"), _f("nsloc"), _f("ntloc")),
             when=When("elform", "in", (1, 11), blank=1)),
        Card((_f("a"), _f("iss"), _f("itt"), _f("j"), _f("sa"), _f("ist")),
             when=When("elform", "in", (2, 12, 13), blank=1)),
        Card((_f("a"), _f("rampt"), _f("stress")), when=When("elform", "==", 3, blank=1)),
        Card((_f("vol"), _f("iner"), _i("cid"), _f("ca"), _f("offset"), _f("rrcon"),
              _f("srcon"), _f("trcon")), when=When("elform", "==", 6, blank=1)),
    )
    secid: int
    elform: int | None = None
    shrf: float | None = None
    qr_irid: int | None = None
    cst: int | None = None
    scoor: float | None = None
    nsm: float | None = None
    naupd: int | None = None
    ts1: float | None = None
    ts2: float | None = None
    tt1: float | None = None
    tt2: float | None = None
    nsloc: float | None = None
    ntloc: float | None = None
    a: float | None = None
    iss: float | None = None
    itt: float | None = None
    j: float | None = None
    sa: float | None = None
    ist: float | None = None
    rampt: float | None = None
    stress: float | None = None
    vol: float | None = None
    iner: float | None = None
    cid: int | None = None
    ca: float | None = None
    offset: float | None = None
    rrcon: float | None = None
    srcon: float | None = None
    trcon: float | None = None

    def __post_init__(self) -> None:
        if (1 if self.elform is None else self.elform) not in {1, 11, 2, 12, 13, 3, 6}:
            raise ParameterError(f"SectionBeam {self.secid}: ELFORM {self.elform} is not "
                                 "supported; use 1, 2, 3, 6, 11, 12 or 13.")


@dataclass(frozen=True, kw_only=True, slots=True)
class SectionSolid(Keyword):
    """*SECTION_SOLID (ELFORM 11 = 1-point multi-material ALE; AET ambient element type)."""

    keyword: ClassVar[str] = "*SECTION_SOLID"
    cards: ClassVar = (Card((_i("secid", defines="section"), _i("elform", zero_default=1),
                             _i("aet"), _U, _U,
                             _U, _f("cohoff"), _f("gaskett"))),)
    secid: int
    elform: int | None = None
    aet: int | None = None
    cohoff: float | None = None
    gaskett: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class SectionSeatbelt(Keyword):
    """*SECTION_SEATBELT: belt cross-section AREA and THICK (for contact)."""

    keyword: ClassVar[str] = "*SECTION_SEATBELT"
    cards: ClassVar = (Card((_i("secid", defines="section"), _f("area"), _f("thick"))),)
    secid: int
    area: float | None = None
    thick: float | None = None


# --- materials and EOS -------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class MatFabric(Keyword):
    """*MAT_FABRIC (MAT_034), orthotropic membrane.

    Conditional cards (manual; reference section 2.3): card 4 (L R C1 C2 C3, leakage) only
    when FVOPT < 0; card 7 (load/unload curves) only for FORM in {4, 14, -14, 24}; card 8 only
    for FORM = -14. Cards 1, 2, 3, 5, 6 are always written.
    """

    keyword: ClassVar[str] = "*MAT_FABRIC"
    cards: ClassVar = (
        Card((_i("mid", defines="material"), _f("ro"), _f("ea"), _f("eb"), _U, _f("prba"),
              _f("prca"), _U)),
        Card((_f("gab"), _U, _U, _f("cse"), _f("el"), _f("prl"), _f("lratio"), _f("damp"))),
        Card((_f("aopt"), _f("flc"), _f("fac"), _f("ela"), _f("lnrc"), _i("form"),
              _i("fvopt"), _f("tsrfac"))),
        Card((_f("l"), _f("r"), _f("c1"), _f("c2"), _f("c3")),
             when=When("fvopt", "<", 0)),
        Card((_U, _f("rgbrth"), _i("a0ref"), _f("a1"), _f("a2"), _f("a3"), _f("x0"),
              _f("x1"))),
        Card((_f("v1"), _f("v2"), _f("v3"), _U, _U, _U, _f("beta"), _i("isrefg"))),
        Card((_i("lca", ref="curve"), _i("lcb", ref="curve"), _i("lcab", ref="curve"),
              _i("lcua", ref="curve"), _i("lcub", ref="curve"), _i("lcuab", ref="curve"),
              _f("rl")), when=When("form", "in", (4, 14, -14, 24))),
        Card((_i("lcaa", ref="curve"), _i("lcbb", ref="curve"), _f("h"), _i("dt"), _U,
              _f("ecoat"), _f("scoat"), _f("tcoat")), when=When("form", "==", -14)),
    )
    mid: int
    ro: float
    ea: float
    eb: float | None = None
    prba: float | None = None
    prca: float | None = None
    gab: float | None = None
    cse: float | None = None
    el: float | None = None
    prl: float | None = None
    lratio: float | None = None
    damp: float | None = None
    aopt: float | None = None
    flc: float | None = None
    fac: float | None = None
    ela: float | None = None
    lnrc: float | None = None
    form: int | None = None
    fvopt: int | None = None
    tsrfac: float | None = None
    l: float | None = None
    r: float | None = None
    c1: float | None = None
    c2: float | None = None
    c3: float | None = None
    rgbrth: float | None = None
    a0ref: int | None = None
    a1: float | None = None
    a2: float | None = None
    a3: float | None = None
    x0: float | None = None
    x1: float | None = None
    v1: float | None = None
    v2: float | None = None
    v3: float | None = None
    beta: float | None = None
    isrefg: int | None = None
    lca: int | None = None
    lcb: int | None = None
    lcab: int | None = None
    lcua: int | None = None
    lcub: int | None = None
    lcuab: int | None = None
    rl: float | None = None
    lcaa: int | None = None
    lcbb: int | None = None
    h: float | None = None
    dt: int | None = None
    ecoat: float | None = None
    scoat: float | None = None
    tcoat: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class MatCableDiscreteBeam(Keyword):
    """*MAT_CABLE_DISCRETE_BEAM (MAT_071): tension-only cable with SECTION_BEAM ELFORM 6;
    E > 0 is Young's modulus (force = E CA strain)."""

    keyword: ClassVar[str] = "*MAT_CABLE_DISCRETE_BEAM"
    cards: ClassVar = (
        Card((_i("mid", defines="material"), _f("ro"), _f("e"), _i("lcid", ref="curve"),
              _f("f0"), _f("tmaxf0"), _f("tramp"), _i("iread"))),
        Card((_i("output"), _f("tstart"), _f("fracl0"), _f("mxeps", zero_default=1e20),
              _f("mxfrc", zero_default=1e20)),
             when=When("iread", "==", 1)),
    )
    mid: int
    ro: float
    e: float
    lcid: int | None = None
    f0: float | None = None
    tmaxf0: float | None = None
    tramp: float | None = None
    iread: int | None = None
    output: int | None = None
    tstart: float | None = None
    fracl0: float | None = None
    mxeps: float | None = None
    mxfrc: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class MatSeatbelt(Keyword):
    """*MAT_SEATBELT: mass per length MPUL, loading/unloading force vs engineering strain
    curves LLCID/ULCID (card 2 only when E > 0, the 2-D belt bending input)."""

    keyword: ClassVar[str] = "*MAT_SEATBELT"
    cards: ClassVar = (
        Card((_i("mid", defines="material"), _f("mpul"), _i("llcid", ref="curve"),
              _i("ulcid", ref="curve"), _f("lmin"), _f("cse"), _f("damp"), _f("e"))),
        Card((_f("a"), _f("i"), _f("j"), _f("as_", label="as"), _f("f", zero_default=1e20),
              _f("m", zero_default=1e20), _f("r", zero_default=0.05)),
             when=When("e", ">", 0.0)),
    )
    mid: int
    mpul: float
    llcid: int
    ulcid: int
    lmin: float | None = None
    cse: float | None = None
    damp: float | None = None
    e: float | None = None
    a: float | None = None
    i: float | None = None
    j: float | None = None
    as_: float | None = None
    f: float | None = None
    m: float | None = None
    r: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class MatNull(Keyword):
    """*MAT_NULL: fluid with an EOS (air), pressure cut-off PC, viscosity MU."""

    keyword: ClassVar[str] = "*MAT_NULL"
    cards: ClassVar = (Card((_i("mid", defines="material"), _f("ro"), _f("pc"), _f("mu"),
                             _f("terod"), _f("cerod"), _f("ym"), _f("pr"))),)
    mid: int
    ro: float
    pc: float | None = None
    mu: float | None = None
    terod: float | None = None
    cerod: float | None = None
    ym: float | None = None
    pr: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class MatRigid(Keyword):
    """*MAT_RIGID (three cards; blank card 2/3 = free rigid body, default axes)."""

    keyword: ClassVar[str] = "*MAT_RIGID"
    cards: ClassVar = (
        Card((_i("mid", defines="material"), _f("ro"), _f("e"), _f("pr"), _f("n"),
              _f("couple"), _f("m"), _s("alias", 10))),
        Card((_f("cmo"), _f("con1"), _f("con2"))),
        Card((_f("lco_or_a1", label="lco/a1"), _f("a2"), _f("a3"), _f("v1"), _f("v2"),
              _f("v3"))),
    )
    mid: int
    ro: float
    e: float
    pr: float
    n: float | None = None
    couple: float | None = None
    m: float | None = None
    alias: str | None = None
    cmo: float | None = None
    con1: float | None = None
    con2: float | None = None
    lco_or_a1: float | None = None
    a2: float | None = None
    a3: float | None = None
    v1: float | None = None
    v2: float | None = None
    v3: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class EosLinearPolynomial(Keyword):
    """*EOS_LINEAR_POLYNOMIAL: p = C0 + C1 mu + C2 mu^2 + C3 mu^3 + (C4 + C5 mu + C6 mu^2) E;
    an ideal gas is C4 = C5 = gamma - 1 with E0 = p0 / (gamma - 1)."""

    keyword: ClassVar[str] = "*EOS_LINEAR_POLYNOMIAL"
    cards: ClassVar = (
        Card((_i("eosid", defines="eos"), _f("c0"), _f("c1"), _f("c2"), _f("c3"), _f("c4"),
              _f("c5"), _f("c6"))),
        Card((_f("e0"), _f("v0"))),
    )
    eosid: int
    c0: float | None = None
    c1: float | None = None
    c2: float | None = None
    c3: float | None = None
    c4: float | None = None
    c5: float | None = None
    c6: float | None = None
    e0: float | None = None
    v0: float | None = None


# --- ALE ------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class AmmgEntry(Record):
    """One *ALE_MULTI-MATERIAL_GROUP card: SID and IDTYPE (0 part set, 1 part). Its position
    (1, 2, ...) is the AMMG id."""

    cards: ClassVar = (Card((_i("sid", ref=RefBy("idtype", _PART_OR_SET)), _i("idtype"))),)
    sid: int
    idtype: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class AleMultiMaterialGroup(Keyword):
    """*ALE_MULTI-MATERIAL_GROUP: the card order defines AMMG ids 1, 2, ..."""

    keyword: ClassVar[str] = "*ALE_MULTI-MATERIAL_GROUP"
    cards: ClassVar = (Repeat("groups"),)
    groups: tuple[AmmgEntry, ...]


_CONTAINER_CARDS = (
    Card((_i("conttyp"), _i("fillopt"), _i("fammg", ref="ammg"), _f("vx"), _f("vy"),
          _f("vz"))),
    Card((_i("sid", ref=RefBy("stype", _PART_OR_SET)), _i("stype"), _i("normdir"),
          _f("xoffset"), _i("icut")), when=When("conttyp", "==", 1)),
    Card((_i("sgsid", ref="segment_set"), _i("normdir"), _f("xoffset"), _i("icut")),
         when=When("conttyp", "==", 2)),
    Card((_f("x0"), _f("y0"), _f("z0"), _f("xcos"), _f("ycos"), _f("zcos")),
         when=When("conttyp", "==", 3)),
    Card((_f("x0"), _f("y0"), _f("z0"), _f("x1"), _f("y1"), _f("z1"), _f("r1"), _f("r2")),
         when=When("conttyp", "==", 4)),
    Card((_f("x0"), _f("y0"), _f("z0"), _f("x1"), _f("y1"), _f("z1"), _i("lcsid")),
         when=When("conttyp", "==", 5)),
    Card((_f("x0"), _f("y0"), _f("z0"), _f("r0")), when=When("conttyp", "==", 6)),
)


@dataclass(frozen=True, kw_only=True, slots=True)
class VolumeFractionContainer(Record):
    """One container of *INITIAL_VOLUME_FRACTION_GEOMETRY: CONTTYP FILLOPT FAMMG VX VY VZ,
    then the one geometry card CONTTYP selects (1 part/part set ``SID STYPE NORMDIR XOFFSET
    ICUT``, 2 segment set ``SGSID NORMDIR XOFFSET ICUT`` (XOFFSET in field 3), 3 plane point
    + normal, 4 cone, 5 box by two opposite corners, 6 sphere)."""

    cards: ClassVar = _CONTAINER_CARDS
    conttyp: int
    fillopt: int | None = None
    fammg: int
    vx: float | None = None
    vy: float | None = None
    vz: float | None = None
    sid: int | None = None
    stype: int | None = None
    sgsid: int | None = None
    normdir: int | None = None
    xoffset: float | None = None
    icut: int | None = None
    x0: float | None = None
    y0: float | None = None
    z0: float | None = None
    xcos: float | None = None
    ycos: float | None = None
    zcos: float | None = None
    x1: float | None = None
    y1: float | None = None
    z1: float | None = None
    r0: float | None = None
    r1: float | None = None
    r2: float | None = None
    lcsid: int | None = None

    def __post_init__(self) -> None:
        if self.conttyp not in {1, 2, 3, 4, 5, 6}:
            raise ParameterError(f"VolumeFractionContainer: CONTTYP must be 1-6 (7, a "
                                 f"*DEFINE_FUNCTION, is not supported). Got {self.conttyp}.")


@dataclass(frozen=True, kw_only=True, slots=True)
class InitialVolumeFractionGeometry(Keyword):
    """*INITIAL_VOLUME_FRACTION_GEOMETRY: background AMMG filling the ALE mesh FMSID, then
    containers that fill (and give a velocity to) a region."""

    keyword: ClassVar[str] = "*INITIAL_VOLUME_FRACTION_GEOMETRY"
    cards: ClassVar = (
        Card((_i("fmsid", ref=RefBy("fmidtyp", _PART_OR_SET)), _i("fmidtyp"),
              _i("bammg", ref="ammg"), _i("ntrace", zero_default=3))),
        Repeat("containers"),
    )
    fmsid: int
    fmidtyp: int | None = None
    bammg: int
    ntrace: int | None = None
    containers: tuple[VolumeFractionContainer, ...] = ()


@dataclass(frozen=True, kw_only=True, slots=True)
class AleReferenceSystemGroup(Keyword):
    """*ALE_REFERENCE_SYSTEM_GROUP: how an ALE mesh moves (PRTYPE 0 Eulerian, 4 following the
    mass-averaged velocity of node set PRID). Card 2 (XC YC ZC EXPLIM EFAC - FRCPAD IEFLG)
    is written for PRTYPE 3, 4 and 9."""

    keyword: ClassVar[str] = "*ALE_REFERENCE_SYSTEM_GROUP"
    cards: ClassVar = (
        Card((_i("sid", ref=RefBy("stype", {0: "part_set", 1: "part", 2: "node_set",
                                            3: "segment_set"})),
              _i("stype"), _i("prtype"),
              _i("prid", ref=RefBy("prtype", {4: "node_set", 9: "part_set"})),
              _i("bctran"), _i("bcexp"), _i("bcrot"), _i("icoord"))),
        Card((_f("xc"), _f("yc"), _f("zc"), _f("explim"), _f("efac"), _U, _f("frcpad"),
              _i("ieflg")), when=When("prtype", "in", (3, 4, 9))),
    )
    sid: int
    stype: int | None = None
    prtype: int | None = None
    prid: int | None = None
    bctran: int | None = None
    bcexp: int | None = None
    bcrot: int | None = None
    icoord: int | None = None
    xc: float | None = None
    yc: float | None = None
    zc: float | None = None
    explim: float | None = None
    efac: float | None = None
    frcpad: float | None = None
    ieflg: int | None = None


# --- coupling and contact ------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class ClisVent(Record):
    """One vent card of *CONSTRAINED_LAGRANGE_IN_SOLID (repeated NVENT times)."""

    cards: ClassVar = (Card((_i("ventsid", ref="segment_set"), _i("ventyp"), _i("vtcoef"),
                             _f("poppres"), _i("coeflc", ref="curve"))),)
    ventsid: int
    ventyp: int | None = None
    vtcoef: int | None = None
    poppres: float | None = None
    coeflc: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ConstrainedLagrangeInSolid(Keyword):
    """*CONSTRAINED_LAGRANGE_IN_SOLID: structure (LSTRSID) to ALE fluid (ALESID) coupling.

    The COUPID/title line exists only in the ``_TITLE`` form, written when ``coupid`` is
    given: the current manual defines TITLE for this keyword (no separate ID option), and
    real decks write ``*CONSTRAINED_LAGRANGE_IN_SOLID_TITLE`` with ``COUPID TITLE`` (PyDyna
    0.13 always writes that line and misreads the plain form; reference section 8.1). Cards
    1-4 are always written, card 5 (Ergun porosity) only for CTYPE 11/12, card 6 once per
    vent.
    """

    keyword: ClassVar[str] = "*CONSTRAINED_LAGRANGE_IN_SOLID"
    options: ClassVar = (("_TITLE", When("coupid", "given")),)
    cards: ClassVar = (
        Card((_i("coupid", defines="coupling"), _s("title", 70)),
             when=When("coupid", "given")),
        Card((_i("lstrsid", ref=RefBy("lstrstyp", {0: "part_set", 1: "part",
                                                   2: "segment_set"})),
              _i("alesid", ref=RefBy("alestyp", _PART_OR_SET)), _i("lstrstyp"),
              _i("alestyp"), _i("nquad"), _i("ctype", zero_default=2),
              _i("direc", zero_default=1), _i("mcoup"))),
        Card((_f("start"), _f("end", zero_default=1e10), _f("pfac", zero_default=0.1),
              _f("fric"), _f("frcmin", zero_default=0.5), _i("norm"),
              _i("normtyp"), _f("damp"))),
        Card((_f("k"), _f("hmin"), _f("hmax"), _i("ileak"), _f("pleak", zero_default=0.1),
              _i("lcidpor", ref="curve"), _i("nvent"), _i("blockage"))),
        Card((_i("iboxid"), _i("ipenchk"), _i("intforc"), _i("ialesof"), _f("lagmul"),
              _f("pfacmm"), _f("thkf"))),
        Card((_f("a1"), _f("b1"), _f("a2"), _f("b2"), _f("a3"), _f("b3"), _U, _f("poreini")),
             when=When("ctype", "in", (11, 12), blank=2)),
        Repeat("vents"),
    )
    coupid: int | None = None
    title: str | None = None
    lstrsid: int
    alesid: int
    lstrstyp: int | None = None
    alestyp: int | None = None
    nquad: int | None = None
    ctype: int | None = None
    direc: int | None = None
    mcoup: int | None = None
    start: float | None = None
    end: float | None = None
    pfac: float | None = None
    fric: float | None = None
    frcmin: float | None = None
    norm: int | None = None
    normtyp: int | None = None
    damp: float | None = None
    k: float | None = None
    hmin: float | None = None
    hmax: float | None = None
    ileak: int | None = None
    pleak: float | None = None
    lcidpor: int | None = None
    nvent: int | None = None
    blockage: int | None = None
    iboxid: int | None = None
    ipenchk: int | None = None
    intforc: int | None = None
    ialesof: int | None = None
    lagmul: float | None = None
    pfacmm: float | None = None
    thkf: float | None = None
    a1: float | None = None
    b1: float | None = None
    a2: float | None = None
    b2: float | None = None
    a3: float | None = None
    b3: float | None = None
    poreini: float | None = None
    vents: tuple[ClisVent, ...] = ()

    def __post_init__(self) -> None:
        if (self.nvent or 0) != len(self.vents):
            raise ParameterError(f"ConstrainedLagrangeInSolid: NVENT ({self.nvent}) must equal "
                                 f"the number of vent cards ({len(self.vents)}).")


_CONTACT_A = ("soft", "sofscl", "lcidab", "maxpar", "sbopt", "depth", "bsort", "frcfrq")
_CONTACT_B = ("penmax", "thkopt", "shlthk", "snlog", "isym", "i2d3d", "sldthk", "sldstf")
_CONTACT_C = ("igap", "ignore", "dprfac", "dtstif", "edgek", "flangl")


@dataclass(frozen=True, kw_only=True, slots=True)
class ContactAutomaticSingleSurface(Keyword):
    """*CONTACT_AUTOMATIC_SINGLE_SURFACE (self-contact); optional cards A, B, C are written
    when any of their fields (or of a later optional card) is given, as the manual requires
    them in order."""

    keyword: ClassVar[str] = "*CONTACT_AUTOMATIC_SINGLE_SURFACE"
    cards: ClassVar = (
        Card((_i("ssid", ref=RefBy("sstyp", {0: "segment_set", 2: "part_set", 3: "part"})),
              _i("msid"), _i("sstyp"), _i("mstyp"), _i("sboxid"), _i("mboxid"), _i("spr"),
              _i("mpr"))),
        Card((_f("fs"), _f("fd"), _f("dc"), _f("vc"), _f("vdc"), _i("penchk"), _f("bt"),
              _f("dt"))),
        Card((_f("sfs", zero_default=1.0), _f("sfm", zero_default=1.0), _f("sst"), _f("mst"),
              _f("sfst", zero_default=1.0), _f("sfmt", zero_default=1.0),
              _f("fsf", zero_default=1.0),
              _f("vsf", zero_default=1.0))),
        Card((_i("soft"), _f("sofscl", zero_default=0.1), _i("lcidab", ref="curve"),
              _f("maxpar", zero_default=1.025), _f("sbopt", zero_default=2),
              _i("depth", zero_default=2), _i("bsort"), _i("frcfrq", zero_default=1)),
             when=When(_CONTACT_A[0], "any_given", _CONTACT_A + _CONTACT_B + _CONTACT_C)),
        Card((_f("penmax"), _i("thkopt"), _i("shlthk"), _i("snlog"), _i("isym"), _i("i2d3d"),
              _f("sldthk"), _f("sldstf")),
             when=When(_CONTACT_B[0], "any_given", _CONTACT_B + _CONTACT_C)),
        Card((_i("igap", zero_default=1), _i("ignore"), _f("dprfac"), _f("dtstif"), _f("edgek"), _U,
              _f("flangl")), when=When(_CONTACT_C[0], "any_given", _CONTACT_C)),
    )
    ssid: int
    msid: int | None = None
    sstyp: int | None = None
    mstyp: int | None = None
    sboxid: int | None = None
    mboxid: int | None = None
    spr: int | None = None
    mpr: int | None = None
    fs: float | None = None
    fd: float | None = None
    dc: float | None = None
    vc: float | None = None
    vdc: float | None = None
    penchk: int | None = None
    bt: float | None = None
    dt: float | None = None
    sfs: float | None = None
    sfm: float | None = None
    sst: float | None = None
    mst: float | None = None
    sfst: float | None = None
    sfmt: float | None = None
    fsf: float | None = None
    vsf: float | None = None
    soft: int | None = None
    sofscl: float | None = None
    lcidab: int | None = None
    maxpar: float | None = None
    sbopt: float | None = None
    depth: int | None = None
    bsort: int | None = None
    frcfrq: int | None = None
    penmax: float | None = None
    thkopt: int | None = None
    shlthk: int | None = None
    snlog: int | None = None
    isym: int | None = None
    i2d3d: int | None = None
    sldthk: float | None = None
    sldstf: float | None = None
    igap: int | None = None
    ignore: int | None = None
    dprfac: float | None = None
    dtstif: float | None = None
    edgek: float | None = None
    flangl: float | None = None


# --- boundary conditions, initial conditions, loads --------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class BoundarySpcSet(Keyword):
    """*BOUNDARY_SPC_SET: fixed DOFs (1 = fixed) of node set NSID; reactions in spcforc."""

    keyword: ClassVar[str] = "*BOUNDARY_SPC_SET"
    cards: ClassVar = (Card((_i("nsid", ref="node_set"), _i("cid"), _i("dofx"), _i("dofy"),
                             _i("dofz"), _i("dofrx"), _i("dofry"), _i("dofrz"))),)
    nsid: int
    cid: int | None = None
    dofx: int | None = None
    dofy: int | None = None
    dofz: int | None = None
    dofrx: int | None = None
    dofry: int | None = None
    dofrz: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class BoundaryPrescribedMotionSet(Keyword):
    """*BOUNDARY_PRESCRIBED_MOTION_SET: DOF (1/2/3 = x/y/z) of node set NSID follows curve
    LCID times SF; VAD 0 = velocity."""

    keyword: ClassVar[str] = "*BOUNDARY_PRESCRIBED_MOTION_SET"
    cards: ClassVar = (Card((_i("nsid", ref="node_set"), _i("dof"), _i("vad"),
                             _i("lcid", ref="curve"), _f("sf", zero_default=1.0), _i("vid"),
                             _f("death", zero_default=1e28),
                             _f("birth"))),)
    nsid: int
    dof: int
    vad: int | None = None
    lcid: int
    sf: float | None = None
    vid: int | None = None
    death: float | None = None
    birth: float | None = None

    def __post_init__(self) -> None:
        if abs(self.dof) in {9, 10, 11} or self.vad == 4:
            raise ParameterError("BoundaryPrescribedMotionSet: DOF 9-11 and VAD 4 need the "
                                 "second card, which parafsi does not write.")


@dataclass(frozen=True, kw_only=True, slots=True)
class BoundaryNonReflecting(Keyword):
    """*BOUNDARY_NON_REFLECTING: absorbing segment set SSID (AD, AS: 0 = on)."""

    keyword: ClassVar[str] = "*BOUNDARY_NON_REFLECTING"
    cards: ClassVar = (Card((_i("ssid", ref="segment_set"), _f("ad"),
                             _f("as_", label="as"))),)
    ssid: int
    ad: float | None = None
    as_: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class InitialVelocityGeneration(Keyword):
    """*INITIAL_VELOCITY_GENERATION: translational (and rotational) velocity of a part set
    (STYP 1), part (STYP 2) or node set (STYP 3); IRIGID = 1 overrides rigid-body inertia
    velocities."""

    keyword: ClassVar[str] = "*INITIAL_VELOCITY_GENERATION"
    cards: ClassVar = (
        Card((_i("id", ref=RefBy("styp", {1: "part_set", 2: "part", 3: "node_set"},
                                 default=1)),
              _i("styp", zero_default=1), _f("omega"), _f("vx"), _f("vy"), _f("vz"), _i("ivatn"),
              _i("icid"))),
        Card((_f("xc"), _f("yc"), _f("zc"), _f("nx"), _f("ny"), _f("nz"), _i("phase"),
              _i("irigid"))),
    )
    id: int
    styp: int | None = None
    omega: float | None = None
    vx: float | None = None
    vy: float | None = None
    vz: float | None = None
    ivatn: int | None = None
    icid: int | None = None
    xc: float | None = None
    yc: float | None = None
    zc: float | None = None
    nx: float | None = None
    ny: float | None = None
    nz: float | None = None
    phase: int | None = None
    irigid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class ConstrainedExtraNodesSet(Keyword):
    """*CONSTRAINED_EXTRA_NODES_SET: nodes of NSID move with rigid part PID."""

    keyword: ClassVar[str] = "*CONSTRAINED_EXTRA_NODES_SET"
    cards: ClassVar = (Card((_i("pid", ref="part"), _i("nsid", ref="node_set"),
                             _i("iflag"))),)
    pid: int
    nsid: int
    iflag: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class _LoadBody(Keyword):
    """*LOAD_BODY_<axis>: base acceleration along the axis from curve LCID x SF; a positive
    value produces body forces toward -axis (so gravity -Z is a +g curve)."""

    cards: ClassVar = (Card((_i("lcid", ref="curve"), _f("sf", zero_default=1.0),
                             _i("lciddr", ref="curve"),
                             _f("xc"), _f("yc"), _f("zc"), _i("cid"))),)
    lcid: int
    sf: float | None = None
    lciddr: int | None = None
    xc: float | None = None
    yc: float | None = None
    zc: float | None = None
    cid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DampingPartStiffness(Keyword):
    """*DAMPING_PART_STIFFNESS: PID COEF; COEF > 0 is the unitless stiffness-weighted
    (Rayleigh) damping of an explicit run, 0.01-0.25 recommended (PyDyna
    ``damping/damping_part_stiffness.py``)."""

    keyword: ClassVar[str] = "*DAMPING_PART_STIFFNESS"
    cards: ClassVar = (Card((_i("pid", ref="part"), _f("coef"))),)
    pid: int
    coef: float


@dataclass(frozen=True, kw_only=True, slots=True)
class LoadBodyZ(_LoadBody):
    """*LOAD_BODY_Z: base acceleration along Z (a positive value: body forces toward -Z)."""

    keyword: ClassVar[str] = "*LOAD_BODY_Z"


@dataclass(frozen=True, kw_only=True, slots=True)
class LoadBodyX(_LoadBody):
    """*LOAD_BODY_X: base acceleration along X (a positive value: body forces toward -X)."""

    keyword: ClassVar[str] = "*LOAD_BODY_X"


@dataclass(frozen=True, kw_only=True, slots=True)
class BoundaryAmbientEos(Keyword):
    """*BOUNDARY_AMBIENT_EOS: the ambient part PID (SECTION_SOLID AET 3/4) is held at the
    internal energy per reference volume of curve LC1 and the relative volume of curve LC2."""

    keyword: ClassVar[str] = "*BOUNDARY_AMBIENT_EOS"
    cards: ClassVar = (Card((_i("pid", ref="part"), _i("lc1", ref="curve"),
                             _i("lc2", ref="curve"))),)
    pid: int
    lc1: int
    lc2: int


@dataclass(frozen=True, kw_only=True, slots=True)
class LoadBodyParts(Keyword):
    """*LOAD_BODY_PARTS: body loads act on the parts of part set PSID only."""

    keyword: ClassVar[str] = "*LOAD_BODY_PARTS"
    cards: ClassVar = (Card((_i("psid", ref="part_set"),)),)
    psid: int


# --- output ---------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseBinaryD3plot(Keyword):
    """*DATABASE_BINARY_D3PLOT: state interval DT; parts in PSETID are excluded."""

    keyword: ClassVar[str] = "*DATABASE_BINARY_D3PLOT"
    cards: ClassVar = (Card((_f("dt"), _i("lcdt", ref="curve"), _i("beam"), _i("npltc"),
                             _i("psetid", ref="part_set"))),)
    dt: float
    lcdt: int | None = None
    beam: int | None = None
    npltc: int | None = None
    psetid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseBinaryD3part(Keyword):
    """*DATABASE_BINARY_D3PART: a second plot database (d3part) holding only the parts of
    PSETID, at its own interval DT (here the air, coarser than d3plot)."""

    keyword: ClassVar[str] = "*DATABASE_BINARY_D3PART"
    cards: ClassVar = (Card((_f("dt"), _i("lcdt", ref="curve"), _i("beam"), _i("npltc"),
                             _i("psetid", ref="part_set"))),)
    dt: float
    lcdt: int | None = None
    beam: int | None = None
    npltc: int | None = None
    psetid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseBinaryD3dump(Keyword):
    """*DATABASE_BINARY_D3DUMP: restart dump every CYCL time steps (files d3dump01, 02, ...;
    per rank in MPP), the files ``r=`` restarts from."""

    keyword: ClassVar[str] = "*DATABASE_BINARY_D3DUMP"
    cards: ClassVar = (Card((_f("cycl"),)),)
    cycl: float


_ASCII_CARD = (Card((_f("dt"), _i("binary"), _i("lcur", ref="curve"),
                    _i("ioopt", zero_default=1))),)


@dataclass(frozen=True, kw_only=True, slots=True)
class _DatabaseAscii(Keyword):
    """ASCII history database: interval DT, BINARY 1 ASCII / 2 binout / 3 both."""

    cards: ClassVar = _ASCII_CARD
    dt: float
    binary: int | None = None
    lcur: int | None = None
    ioopt: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseGlstat(_DatabaseAscii):
    """*DATABASE_GLSTAT: global energies (glstat)."""

    keyword: ClassVar[str] = "*DATABASE_GLSTAT"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseMatsum(_DatabaseAscii):
    """*DATABASE_MATSUM: per-part energies and momentum (matsum)."""

    keyword: ClassVar[str] = "*DATABASE_MATSUM"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseNodout(_DatabaseAscii):
    """*DATABASE_NODOUT: kinematics of the *DATABASE_HISTORY_NODE nodes (nodout)."""

    keyword: ClassVar[str] = "*DATABASE_NODOUT"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseSpcforc(_DatabaseAscii):
    """*DATABASE_SPCFORC: SPC reaction forces (spcforc)."""

    keyword: ClassVar[str] = "*DATABASE_SPCFORC"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseRbdout(_DatabaseAscii):
    """*DATABASE_RBDOUT: rigid-body kinematics (rbdout)."""

    keyword: ClassVar[str] = "*DATABASE_RBDOUT"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseSecforc(_DatabaseAscii):
    """*DATABASE_SECFORC: cross-section forces (secforc)."""

    keyword: ClassVar[str] = "*DATABASE_SECFORC"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseSbtout(_DatabaseAscii):
    """*DATABASE_SBTOUT: seatbelt element forces (sbtout)."""

    keyword: ClassVar[str] = "*DATABASE_SBTOUT"


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseElout(_DatabaseAscii):
    """*DATABASE_ELOUT: element data of the *DATABASE_HISTORY_* elements (elout)."""

    keyword: ClassVar[str] = "*DATABASE_ELOUT"


@dataclass(frozen=True, kw_only=True, slots=True)
class FsiSurface(Record):
    """One *DATABASE_FSI surface: DBFSI_ID, SID of SIDTYPE (0 part set, 1 part, 2 segment
    set), switched-mass SWID, ..., NDSETID (moments about nodes)."""

    cards: ClassVar = (Card((_i("dbfsi_id"), _i("sid", ref=RefBy("sidtype", {
        0: "part_set", 1: "part", 2: "segment_set"})), _i("sidtype"), _i("swid"),
        _i("convid"), _i("ndsetid", ref="node_set"), _i("cid"))),)
    dbfsi_id: int
    sid: int
    sidtype: int | None = None
    swid: int | None = None
    convid: int | None = None
    ndsetid: int | None = None
    cid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseFsi(Keyword):
    """*DATABASE_FSI: coupling forces and pressure per surface (dbfsi)."""

    keyword: ClassVar[str] = "*DATABASE_FSI"
    cards: ClassVar = (Card((_f("dtout"), _i("binary", zero_default=1))), Repeat("surfaces"))
    dtout: float
    binary: int | None = None
    surfaces: tuple[FsiSurface, ...]


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseCrossSectionSet(Keyword):
    """*DATABASE_CROSS_SECTION_SET: section through node set NSID and the beam set BSID
    (HSID a solid set, SSID a shell set, TSID a thick-shell set, DSID a discrete set, all
    optional); forces in secforc."""

    keyword: ClassVar[str] = "*DATABASE_CROSS_SECTION_SET"
    cards: ClassVar = (Card((_i("nsid", ref="node_set"), _i("hsid", ref="solid_set"),
                             _i("bsid", ref="beam_set"), _i("ssid", ref="shell_set"),
                             _i("tsid"), _i("dsid"), _i("id", ref="rigid_part"),
                             _i("itype"))),)
    nsid: int
    hsid: int | None = None
    bsid: int | None = None
    ssid: int | None = None
    tsid: int | None = None
    dsid: int | None = None
    id: int | None = None
    itype: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseHistoryNode(Keyword):
    """*DATABASE_HISTORY_NODE: nodes written to nodout (eight per card)."""

    keyword: ClassVar[str] = "*DATABASE_HISTORY_NODE"
    cards: ClassVar = (IdList("ids", ref="node"),)
    ids: tuple[int, ...]


@dataclass(frozen=True, kw_only=True, slots=True)
class DatabaseHistoryBeamSet(Keyword):
    """*DATABASE_HISTORY_BEAM_SET: beam sets written to elout (eight per card)."""

    keyword: ClassVar[str] = "*DATABASE_HISTORY_BEAM_SET"
    cards: ClassVar = (IdList("ids", ref="beam_set"),)
    ids: tuple[int, ...]
