"""GO / NO-GO of a stream of predictions: confirmation, hysteresis and a trend check.

The GO rule for *one* prediction is :func:`parafsi.dynamics.decide_release` (the overlap
fraction of the predicted circle with the landing area against the threshold, the same rule
``parafsi predict`` decides with); :class:`ReleaseDecider` composes it with what only a
stream has. Rules, in order (every NO-GO carries its reason and a machine-readable ``code``):

1. Any fault (no or stale fix, no velocity, no or incomplete wind, NaN, predictor failure)
   is NO-GO and clears the confirmation count. Faults are decided by the loop and passed in.
2. *Raw* criterion: the single-prediction rule, overlap ``f >= go_threshold`` (0.8, the seed
   paper's 80 %; :func:`parafsi.dynamics.decision.meets_threshold`).
3. Entering GO needs the raw criterion on ``confirm_count`` consecutive fixes (timer
   re-evaluations between fixes do not count) and a trend that is not receding (the circle
   is not simultaneously losing overlap and moving away from the area centre):
   reference/dynamics.md §5.6, "release when f >= 0.8 and the trend is favourable".
4. Once GO, GO holds while ``f >= go_threshold - hysteresis`` (a Schmitt trigger, so GPS
   noise of a few metres does not toggle the command every second); below that, NO-GO.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .._validation import check_integer, check_interval, check_nonnegative, check_positive
from ..dynamics.decision import ReleaseDecision, decide_release, meets_threshold
from ..dynamics.wind import MAX_EXTRAPOLATION_M, MAX_LEVEL_GAP_M

__all__ = ["DECISION_CODES", "Decision", "DecisionSettings", "ReleaseDecider"]

#: Every reason code the loop can report.
DECISION_CODES = (
    "go", "go_held", "confirming", "receding", "overlap_low",
    "no_fix", "stale_fix", "no_velocity", "invalid_fix", "poor_fix", "outlier",
    "out_of_order", "no_wind", "wind_lost", "wind_unreadable", "wind_expired",
    "wind_coverage", "wind_gap", "below_ground", "below_deployment_height", "not_finite",
    "prediction_failed", "skipped",
    "internal_error",
)


@dataclass(frozen=True, kw_only=True, slots=True)
class DecisionSettings:
    """Thresholds of the release decision.

    Parameters
    ----------
    go_threshold : float, default: 0.8
        Overlap fraction for GO [-] (seed paper: 80 %).
    hysteresis : float, default: 0.05
        GO holds until the overlap drops below ``go_threshold - hysteresis`` [-].
    confirm_count : int, default: 2
        Consecutive evaluations meeting the threshold before GO (1 = immediate).
    check_trend : bool, default: True
        Refuse to *enter* GO while the circle recedes (overlap falling and the centre moving
        away from the area centre).
    stale_after_s : float, default: 2.5
        A fix older than this at decision time is stale [s]: at 1 Hz, one missed fix is
        tolerated, two are not.
    max_wind_extrapolation_m : float, default: 50.0
        How far the release may be above the highest wind level (whose value is held above
        it) before the profile counts as incomplete [m]
        (:data:`parafsi.dynamics.wind.MAX_EXTRAPOLATION_M`).
    max_wind_gap_m : float, default: 500.0
        Largest gap between the wind levels that bracket the release height [m]
        (:data:`parafsi.dynamics.wind.MAX_LEVEL_GAP_M`); wider: NO-GO ``wind_gap``.
    """

    go_threshold: float = 0.8
    hysteresis: float = 0.05
    confirm_count: int = 2
    check_trend: bool = True
    stale_after_s: float = 2.5
    max_wind_extrapolation_m: float = MAX_EXTRAPOLATION_M
    max_wind_gap_m: float = MAX_LEVEL_GAP_M

    def __post_init__(self) -> None:
        check_interval("DecisionSettings", "go_threshold", self.go_threshold, low=0.0,
                       high=1.0, closed=(False, True))
        check_interval("DecisionSettings", "hysteresis", self.hysteresis, low=0.0,
                       high=self.go_threshold, closed=(True, False))
        check_integer("DecisionSettings", "confirm_count", self.confirm_count, minimum=1)
        check_nonnegative("DecisionSettings", "stale_after_s", self.stale_after_s, unit="s")
        check_nonnegative("DecisionSettings", "max_wind_extrapolation_m",
                          self.max_wind_extrapolation_m, unit="m")
        check_positive("DecisionSettings", "max_wind_gap_m", self.max_wind_gap_m, unit="m")


@dataclass(frozen=True, kw_only=True, slots=True)
class Decision:
    """A release decision: ``go``, the reason ``code`` (:data:`DECISION_CODES`), the
    human-readable ``reason`` and whether the raw criterion held.

    Parameters
    ----------
    go : bool
        The command: True for GO (release), False for NO-GO.
    code : str
        Machine-readable reason, one of :data:`DECISION_CODES` (e.g. ``"go"``,
        ``"confirming"``, ``"stale_fix"``).
    reason : str
        Human-readable reason for the log and the live view.
    raw_go : bool, default: False
        Whether the raw criterion ``overlap >= go_threshold`` held on this evaluation,
        independent of confirmation, trend and hysteresis (False for faults).
    """

    go: bool
    code: str
    reason: str
    raw_go: bool = False

    @property
    def label(self) -> str:
        """``GO`` or ``NO-GO``."""
        return "GO" if self.go else "NO-GO"


class ReleaseDecider:
    """Stateful GO/NO-GO (see the module docstring).

    Parameters
    ----------
    settings : DecisionSettings
        Thresholds.
    """

    # Overlap changes below this are "flat" for the trend test (noise of the polygon
    # intersection is ~1e-4).
    _TREND_EPS = 1e-3

    def __init__(self, settings: DecisionSettings | None = None) -> None:
        self.settings = settings or DecisionSettings()
        self._go = False
        self._streak = 0
        self._prev: tuple[float, float] | None = None    # (overlap, distance to centre)

    @property
    def go(self) -> bool:
        """Current state."""
        return self._go

    def fault(self, code: str, reason: str) -> Decision:
        """NO-GO for a fault; clears the confirmation and the trend history."""
        self._go = False
        self._streak = 0
        self._prev = None
        return Decision(go=False, code=code, reason=reason)

    def decide(self, prediction: Any, area: Any, *, new_fix: bool = True
               ) -> tuple[Decision, ReleaseDecision]:
        """The single-prediction rule (:func:`parafsi.dynamics.decide_release`) composed
        with the stream rules of :meth:`evaluate`.

        Parameters
        ----------
        prediction : Prediction
            Anything with ``mean_ne_m``, ``radius_m`` and ``probability``, in the area's
            frame.
        area : CircleArea or PolygonArea
            The landing area.
        new_fix : bool, default: True
            False for a timer re-evaluation (see :meth:`evaluate`).

        Returns
        -------
        tuple
            ``(Decision, ReleaseDecision)``: the stream's decision and the single one.
        """
        single = decide_release(prediction, area, threshold=self.settings.go_threshold)
        return self.evaluate(single.fraction, single.distance_m, new_fix=new_fix), single

    def evaluate(self, overlap: float, distance_m: float, *, new_fix: bool = True
                 ) -> Decision:
        """Decide from the overlap [-] and the circle centre's distance to the area
        centre [m].

        ``new_fix=False`` marks a re-evaluation without a new fix (a timer decision): it can
        hold or end a GO but never counts towards the confirmation, so GO always rests on
        ``confirm_count`` distinct fixes.
        """
        s = self.settings
        if not (math.isfinite(overlap) and math.isfinite(distance_m)):
            return self.fault("not_finite", f"overlap {overlap} or distance {distance_m} m "
                                            "is not finite")
        prev, self._prev = self._prev, (overlap, distance_m)
        raw = meets_threshold(overlap, s.go_threshold)
        pct = f"overlap {100 * overlap:.1f} %"
        if self._go:
            if meets_threshold(overlap, s.go_threshold - s.hysteresis):
                self._streak += 1
                if raw:
                    return Decision(go=True, code="go", raw_go=True,
                                    reason=f"{pct} >= {100 * s.go_threshold:.0f} %")
                return Decision(go=True, code="go_held", raw_go=False,
                                reason=f"GO held: {pct} >= hold threshold "
                                       f"{100 * (s.go_threshold - s.hysteresis):.0f} %")
            self._go = False
            self._streak = 0
            return Decision(go=False, code="overlap_low",
                            reason=f"{pct} < hold threshold "
                                   f"{100 * (s.go_threshold - s.hysteresis):.0f} %")
        if not raw:
            self._streak = 0
            return Decision(go=False, code="overlap_low",
                            reason=f"{pct} < {100 * s.go_threshold:.0f} %")
        if not new_fix:
            return Decision(go=False, code="confirming", raw_go=True,
                            reason=f"{pct} >= {100 * s.go_threshold:.0f} %, waiting for a new "
                                   f"fix ({self._streak}/{s.confirm_count})")
        self._streak += 1
        if s.check_trend and prev is not None and (
                overlap < prev[0] - self._TREND_EPS and distance_m > prev[1]):
            return Decision(go=False, code="receding", raw_go=True,
                            reason=f"{pct} but falling (from {100 * prev[0]:.1f} %) and the "
                                   "circle moves away from the area centre")
        if self._streak < s.confirm_count:
            return Decision(go=False, code="confirming", raw_go=True,
                            reason=f"{pct} >= {100 * s.go_threshold:.0f} %, confirming "
                                   f"({self._streak}/{s.confirm_count})")
        self._go = True
        return Decision(go=True, code="go", raw_go=True,
                        reason=f"{pct} >= {100 * s.go_threshold:.0f} %")
