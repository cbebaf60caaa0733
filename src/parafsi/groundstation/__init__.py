"""Online ground station: live GPS and wind in, impact circle and release decision out.

The loop (:class:`WatchLoop`, ``parafsi watch``) reads GPS (NMEA 0183 GGA/RMC with verified
checksums, or CSV) and wind (profile files re-read when they change, or a stream of
measured layers) from files replayed at recorded or accelerated speed, UDP or serial
devices; estimates the release state (position, velocity from successive fixes, release
latency compensation); asks a :class:`Predictor` for the impact circle; and decides GO /
NO-GO from the fraction of the circle inside the landing area (80 %, with confirmation and
hysteresis). Faults (garbage, bad checksums, stale fixes, lost wind, NaN, predictor
errors) never stop it and never give GO. Every input line and every decision is logged.

The model of the world is :mod:`parafsi.dynamics`'s: the frame (:class:`LocalFrame`), the
wind (:class:`WindProfile` and its file reader), the landing areas and their overlap
(:class:`CircleArea`, :class:`PolygonArea`, :func:`read_landing_area`) and the GO rule for
one prediction (:func:`parafsi.dynamics.decide_release`); they are re-exported here. This
package adds only what is live: sources, fix decoding, the estimator, wind files re-read on
change and layer streams, and the stream rules of the decision (confirmation, hysteresis,
trend, faults, staleness). The descent model is reached through
:mod:`parafsi.groundstation.dynamics_adapter`; a closed-form :class:`AnalyticPredictor`
serves the tests and is a fast baseline.
"""

from __future__ import annotations

from ..dynamics.decision import CircleArea, PolygonArea, parse_area_circle, read_landing_area
from ..dynamics.geodesy import LocalFrame
from .decision import DECISION_CODES, Decision, DecisionSettings, ReleaseDecider
from .estimator import EstimatorSettings, FixVerdict, ReleaseStateEstimator
from .fixes import LINE_STATUSES, DecodedLine, GpsDecoder, GpsFix
from .loop import WatchLoop, WatchSettings, WatchSummary, run_watch
from .nmea import GgaSentence, NmeaError, RmcSentence, format_gga, format_rmc, parse_sentence
from .predictor import (
    AnalyticPredictor,
    Prediction,
    Predictor,
    ReleaseState,
    radius_at_probability,
)
from .sources import ReplayFile, SerialSource, UdpSource, parse_source
from .wind import LayerStream, WindFileSource, WindLayer, WindProfile

__all__ = [
    "DECISION_CODES",
    "LINE_STATUSES",
    "AnalyticPredictor",
    "CircleArea",
    "Decision",
    "DecisionSettings",
    "DecodedLine",
    "EstimatorSettings",
    "FixVerdict",
    "GgaSentence",
    "GpsDecoder",
    "GpsFix",
    "LayerStream",
    "LocalFrame",
    "NmeaError",
    "PolygonArea",
    "Prediction",
    "Predictor",
    "ReleaseDecider",
    "ReleaseState",
    "ReleaseStateEstimator",
    "ReplayFile",
    "RmcSentence",
    "SerialSource",
    "UdpSource",
    "WatchLoop",
    "WatchSettings",
    "WatchSummary",
    "WindFileSource",
    "WindLayer",
    "WindProfile",
    "format_gga",
    "format_rmc",
    "parse_area_circle",
    "parse_sentence",
    "parse_source",
    "radius_at_probability",
    "read_landing_area",
    "run_watch",
]
