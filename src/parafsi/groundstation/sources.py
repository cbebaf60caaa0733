"""Line sources: file replay (recorded or accelerated speed), UDP, serial devices.

A SOURCE string is

* ``udp://HOST:PORT`` - datagrams of one or more lines (use ``127.0.0.1`` for a local
  radio bridge; ``PORT`` 0 lets the system choose);
* ``serial:DEVICE[?baud=N]``, or a character-device path such as ``/dev/ttyUSB0`` or
  ``COM3`` - read with pyserial; ``DEVICE`` may also be a pyserial URL (``socket://``,
  ``rfc2217://``, ``loop://``);
* anything else - a file to replay.

Live sources run one reader thread each and put :class:`RawLine` records on a queue; the
arrival time is stamped when the line is read. A replay knows every line's recorded time in
advance (:class:`ReplayFile`), so the loop can schedule it on a simulated clock.
"""

from __future__ import annotations

import logging
import math
import os
import queue
import re
import socket
import stat
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

from .._exceptions import ParameterError, ReadError
from .fixes import GpsDecoder
from .nmea import NmeaError, RmcSentence, parse_sentence
from .wind import is_layer_header, parse_layer_line

__all__ = [
    "DEFAULT_BAUD",
    "SOURCE_SCHEMES",
    "LiveSource",
    "RawLine",
    "ReplayFile",
    "SerialSource",
    "UdpSource",
    "gps_timeline",
    "layer_timeline",
    "parse_source",
]

logger = logging.getLogger(__name__)

#: Default serial speed [baud]. NMEA 0183 specifies 4800 Bd; most current receivers (u-blox,
#: MediaTek) ship at 9600 Bd. Override with ``?baud=N``.
DEFAULT_BAUD = 9600
_READ_TIMEOUT_S = 0.2          # how often reader threads look at the stop flag [s]
#: Longest line kept whole [bytes]; longer runs without a newline are passed on as one
#: (garbage) line. NMEA 0183 sentences are at most 82 characters.
MAX_LINE_BYTES = 4096
_MAX_DATAGRAM = 65535


@dataclass(slots=True)
class RawLine:
    """One input line.

    ``record_time_s`` is the recorded station time of a replayed line (None for live
    lines); ``wall_time_s`` (``time.time()``) and ``perf_s`` (``time.perf_counter()``) are
    stamped on arrival (on delivery for replays).

    Parameters
    ----------
    channel : str
        Input the line belongs to: ``"gps"`` or ``"wind"``.
    data : bytes
        The line as received, without its line ending; empty when ``error`` is set.
    source : str
        Name of the source (``"file:drift.nmea"``, ``"udp://127.0.0.1:10110"``,
        ``"serial:/dev/ttyUSB0"``) for the logs.
    record_time_s : float or None, default: None
        Recorded time of a replayed line (POSIX UTC) [s]; None for live lines.
    wall_time_s : float, default: 0.0
        ``time.time()`` at arrival (POSIX UTC) [s].
    perf_s : float, default: 0.0
        ``time.perf_counter()`` at arrival [s]; the start of the decision latency.
    error : str or None, default: None
        Message of a reader failure (device lost, socket error); None for a real line.
    """

    channel: str
    data: bytes
    source: str
    record_time_s: float | None = None
    wall_time_s: float = 0.0
    perf_s: float = 0.0
    error: str | None = None       # set (with empty data) when a reader reports a failure


# --------------------------------------------------------------------------------------------
# Replay


#: Lines per second a live source passes on that are not NMEA sentences with a valid
#: checksum (CSV fixes, wind layers, garbage); the rest are dropped and counted
#: (``garbage_dropped`` in the summary). Checksummed NMEA always passes.
MAX_UNCHECKED_LINES_PER_S = 50


def _nmea_checksum_ok(line: bytes) -> bool:
    """``$...*hh`` with the XOR checksum right (cheap: the reader thread runs it per line)."""
    line = line.strip()
    if len(line) < 6 or line[:1] not in (b"$", b"!") or line[-3:-2] != b"*":
        return False
    try:
        want = int(line[-2:], 16)
    except ValueError:
        return False
    x = 0
    for b in line[1:-3]:
        x ^= b
    return x == want


def _split_lines(data: bytes) -> list[bytes]:
    lines = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n").split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    return lines


def _fill(times: list[float | None], source: str) -> list[float]:
    known = [t for t in times if t is not None]
    if not known:
        raise ReadError(f"Replay file {source!r} has no time stamps: cannot replay it at "
                        "its recorded speed (NMEA GGA/RMC times or a CSV time column needed).")
    out, last = [], known[0]
    for t in times:
        if t is not None and t >= last - 1e-9:
            last = t
        out.append(last)                         # never go back in time
    return out


def gps_timeline(lines: Sequence[bytes], source: str) -> list[float]:
    """Recorded time of every line of a GPS log [s, POSIX UTC] (time-less lines inherit
    the previous time stamp; the date of GGA sentences before the first RMC is that RMC's
    date).

    Parameters
    ----------
    lines : sequence of bytes
        Every line of the log (NMEA or CSV), without line endings.
    source : str
        Name of the log for error messages.

    Returns
    -------
    list of float
        One non-decreasing time per line [s]; lines before the first time stamp get it too.

    Raises
    ------
    ReadError
        When no line carries a time stamp.
    """
    first_date = None
    for raw in lines:
        text = raw.decode("ascii", errors="replace")
        if "RMC" in text[:7]:
            try:
                s = parse_sentence(text)
            except NmeaError:
                continue
            if isinstance(s, RmcSentence) and s.date is not None:
                first_date = s.date
                break
    dec = GpsDecoder(fallback_date=first_date)
    return _fill([dec.decode(raw.decode("ascii", errors="replace")).time_s for raw in lines],
                 source)


def layer_timeline(lines: Sequence[bytes], source: str) -> list[float]:
    """Recorded time of every line of a wind-layer log [s, POSIX UTC].

    Parameters
    ----------
    lines : sequence of bytes
        Every line of the log (JSON objects or CSV rows, optionally with a CSV header and
        ``#`` comments), without line endings.
    source : str
        Name of the log for error messages.

    Returns
    -------
    list of float
        One non-decreasing time per line [s]: lines without a time (header, comments,
        unreadable or time-less layers) inherit the previous one.

    Raises
    ------
    ReadError
        When no layer carries a time.
    """
    header = None
    times: list[float | None] = []
    for raw in lines:
        text = raw.decode("utf-8", errors="replace")
        t = None
        if text.strip() and not text.lstrip().startswith("#"):
            h = is_layer_header(text)
            if h is not None:
                header = h
            else:
                try:
                    t = parse_layer_line(text, header).time_s
                except ReadError:
                    t = None
        times.append(t)
    return _fill(times, source)


class ReplayFile:
    """A recorded file replayed line by line at its recorded times.

    Parameters
    ----------
    path : path-like
        The file.
    channel : str
        ``gps`` or ``wind``.
    timeline : callable
        ``timeline(lines, source) -> times`` (:func:`gps_timeline`,
        :func:`layer_timeline`).
    """

    def __init__(self, path: str | os.PathLike, channel: str,
                 timeline: Callable[[Sequence[bytes], str], list[float]]) -> None:
        self.path = Path(path)
        self.channel = channel
        try:
            data = self.path.read_bytes()
        except OSError as err:
            raise ReadError(f"Cannot read replay file {str(self.path)!r}: "
                            f"{err.strerror or err}.") from err
        self.lines = _split_lines(data)
        self.name = f"file:{self.path.name}"
        self.times = timeline(self.lines, str(self.path)) if self.lines else []
        self._i = 0

    def __len__(self) -> int:
        return len(self.lines)

    @property
    def position(self) -> int:
        """Lines delivered so far."""
        return self._i

    def peek_time(self) -> float | None:
        """Recorded time of the next line, None at the end."""
        return self.times[self._i] if self._i < len(self.lines) else None

    def pop(self) -> RawLine:
        """The next line, stamped with the current wall and performance clocks."""
        i = self._i
        self._i += 1
        return RawLine(channel=self.channel, data=self.lines[i], source=self.name,
                       record_time_s=self.times[i], wall_time_s=time.time(),
                       perf_s=time.perf_counter())


# --------------------------------------------------------------------------------------------
# Live sources


class LiveSource:
    """Base of the threaded sources: :meth:`start` opens and launches the reader.

    A reader that fails (device unplugged, socket error) reports the error on the queue
    (a :class:`RawLine` with ``error`` set), closes the device and reopens it every
    ``reconnect_s`` until it works again or the source is closed.

    Parameters
    ----------
    channel : str
        Input the lines feed: ``"gps"`` or ``"wind"``; stamped on every :class:`RawLine`.
    """

    name = "live"
    reconnect_s = 1.0

    def __init__(self, channel: str) -> None:
        self.channel = channel
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._queue: queue.Queue | None = None
        self.errors = 0
        self.dropped = 0
        self._window_start, self._window_lines = -math.inf, 0

    def open(self) -> None:
        """Open the device or socket (idempotent)."""

    def _drop(self) -> None:
        """Close the device after a failure so that :meth:`open` reopens it."""

    def _read_loop(self) -> None:          # pragma: no cover - overridden
        raise NotImplementedError

    def _put(self, data: bytes) -> None:
        if not _nmea_checksum_ok(data):
            # anything but a checksummed NMEA sentence is rate-limited: a flood of garbage
            # is counted and dropped here, so it cannot starve the valid fixes behind it
            now = time.monotonic()
            if now - self._window_start >= 1.0:
                self._window_start, self._window_lines = now, 0
            if self._window_lines >= MAX_UNCHECKED_LINES_PER_S:
                self.dropped += 1
                return
            self._window_lines += 1
        self._queue.put(RawLine(channel=self.channel, data=data, source=self.name,
                                wall_time_s=time.time(), perf_s=time.perf_counter()))

    def start(self, q: queue.Queue) -> None:
        """Open and start the reader thread, which puts :class:`RawLine` on ``q``."""
        self.open()
        self._queue = q
        self._thread = threading.Thread(target=self._run, name=f"parafsi-{self.name}",
                                        daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self.open()
                self._read_loop()
                return
            except Exception as err:  # a failing reader reports and retries, never dies
                self.errors += 1
                logger.error("reader %s failed: %s", self.name, err)
                self._queue.put(RawLine(channel=self.channel, data=b"", source=self.name,
                                        wall_time_s=time.time(), perf_s=time.perf_counter(),
                                        error=str(err)))
                self._drop()
                if self._stop.wait(self.reconnect_s):
                    return

    @property
    def alive(self) -> bool:
        """The reader thread is running."""
        return self._thread is not None and self._thread.is_alive()

    def close(self) -> None:
        """Stop the reader and release the device."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)


class UdpSource(LiveSource):
    """Lines from UDP datagrams (a datagram may hold several lines).

    Parameters
    ----------
    host : str
        Address to bind (``127.0.0.1`` for a local bridge).
    port : int
        UDP port (0: the system picks one; see :attr:`address`).
    channel : str
        ``gps`` or ``wind``.
    """

    def __init__(self, host: str, port: int, channel: str) -> None:
        super().__init__(channel)
        self.host, self.port = host, port
        self._sock: socket.socket | None = None
        self.name = f"udp://{host}:{port}"

    def open(self) -> None:
        if self._sock is not None:
            return
        try:
            info = socket.getaddrinfo(self.host, self.port, type=socket.SOCK_DGRAM)[0]
            sock = socket.socket(info[0], socket.SOCK_DGRAM)
            sock.bind(info[4])
        except OSError as err:
            raise ReadError(f"Cannot listen on udp://{self.host}:{self.port}: "
                            f"{err.strerror or err}.") from err
        sock.settimeout(_READ_TIMEOUT_S)
        self._sock = sock
        self.port = sock.getsockname()[1]
        self.name = f"udp://{self.host}:{self.port}"

    @property
    def address(self) -> tuple[str, int]:
        """The bound (host, port) after :meth:`open`."""
        self.open()
        return self._sock.getsockname()[:2]

    def _read_loop(self) -> None:
        while not self._stop.is_set():
            try:
                data, _ = self._sock.recvfrom(_MAX_DATAGRAM)
            except TimeoutError:
                continue
            except OSError:
                if self._stop.is_set():
                    return
                raise
            for line in _split_lines(data):
                self._put(line)

    def _drop(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def close(self) -> None:
        super().close()
        self._drop()


class SerialSource(LiveSource):
    """Lines from a serial device (or any pyserial URL).

    Parameters
    ----------
    device : str
        ``/dev/ttyUSB0``, ``COM3`` or a pyserial URL such as ``socket://127.0.0.1:5000``.
    baud : int
        Speed [baud].
    channel : str
        ``gps`` or ``wind``.
    """

    def __init__(self, device: str, baud: int, channel: str) -> None:
        super().__init__(channel)
        self.device, self.baud = device, baud
        self._port = None
        self.name = f"serial:{device}"

    def open(self) -> None:
        if self._port is not None:
            return
        import serial

        try:
            self._port = serial.serial_for_url(self.device, baudrate=self.baud,
                                               timeout=_READ_TIMEOUT_S)
        except (serial.SerialException, ValueError, OSError) as err:
            raise ReadError(f"Cannot open serial device {self.device!r} at {self.baud} Bd: "
                            f"{err}.") from err

    def _read_loop(self) -> None:
        buf = b""
        while not self._stop.is_set():
            chunk = self._port.read(max(1, self._port.in_waiting or 1))
            if not chunk:
                continue
            buf += chunk
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                self._put(line.rstrip(b"\r"))
            if len(buf) > MAX_LINE_BYTES:            # a device babbling without newlines
                self._put(buf)
                buf = b""

    def _drop(self) -> None:
        if self._port is not None:
            try:
                self._port.close()
            except Exception:  # closing a vanished device may fail; it is gone either way
                logger.debug("closing %s failed", self.name, exc_info=True)
            self._port = None

    def close(self) -> None:
        super().close()
        self._drop()


# --------------------------------------------------------------------------------------------
# SOURCE strings


def _udp(spec: str, channel: str, baud: int) -> UdpSource:
    u = urlsplit(spec)
    try:
        port = u.port
    except ValueError as err:           # urllib: "Port out of range 0-65535" or not a number
        raise ParameterError(f"UDP source {spec!r}: the port must be an integer in "
                             f"[0, 65535] ({err}).") from err
    if u.hostname is None or port is None:
        raise ParameterError(f"UDP source {spec!r} must be udp://HOST:PORT, e.g. "
                             "udp://127.0.0.1:10110.")
    return UdpSource(u.hostname, port, channel)


def _serial(spec: str, channel: str, baud: int) -> SerialSource:
    rest = spec[len("serial:"):]
    if rest.startswith("//") and not re.match(r"//[a-z0-9]+://", rest):
        rest = rest[2:]
    device, _, query = rest.partition("?")
    if not device:
        raise ParameterError(f"Serial source {spec!r} names no device, e.g. "
                             "serial:/dev/ttyUSB0?baud=9600.")
    params = parse_qs(query)
    if "baud" in params:
        try:
            baud = int(params["baud"][0])
        except ValueError as err:
            raise ParameterError(f"Serial source {spec!r}: baud must be an integer.") from err
    if baud <= 0:
        raise ParameterError(f"Serial source {spec!r}: baud must be > 0, got {baud}.")
    return SerialSource(device, baud, channel)


#: URL scheme -> builder(spec, channel, default_baud) of a live source.
SOURCE_SCHEMES: dict[str, Callable[[str, str, int], LiveSource]] = {
    "udp": _udp,
    "serial": _serial,
}


def _is_serial_device(spec: str) -> bool:
    if re.fullmatch(r"COM\d+", spec, flags=re.IGNORECASE):
        return True
    try:
        return stat.S_ISCHR(os.stat(spec).st_mode)
    except OSError:
        return False


def parse_source(spec: str, *, channel: str, baud: int = DEFAULT_BAUD) -> LiveSource | Path:
    """A live source for a URL or device, or the :class:`~pathlib.Path` of a file to replay.

    Parameters
    ----------
    spec : str
        The SOURCE string (see the module docstring): ``udp://HOST:PORT``,
        ``serial:DEVICE[?baud=N]``, a character device or ``COM<n>``, or a file path.
    channel : str
        Input the source feeds, ``"gps"`` or ``"wind"``; also names it in error messages.
    baud : int, default: 9600
        Serial speed [baud] when ``spec`` does not give ``?baud=N``
        (:data:`DEFAULT_BAUD`); ignored by UDP and files.

    Returns
    -------
    LiveSource or pathlib.Path
        A :class:`UdpSource` or :class:`SerialSource` (not opened yet), or the file.

    Raises
    ------
    ParameterError
        For an unknown scheme or a file that does not exist.
    """
    scheme = spec.split(":", 1)[0].lower() if ":" in spec else ""
    if scheme in SOURCE_SCHEMES:
        return SOURCE_SCHEMES[scheme](spec, channel, baud)
    if _is_serial_device(spec):
        return SerialSource(spec, baud, channel)
    if re.match(r"^[a-z][a-z0-9+.-]*://", spec):
        raise ParameterError(f"Unknown {channel} source scheme in {spec!r}. Choose one of: "
                             f"{', '.join(s + '://' for s in SOURCE_SCHEMES)}, a serial "
                             "device, or a file to replay.")
    path = Path(spec)
    if not path.is_file():
        raise ParameterError(f"{channel} source {spec!r} is neither udp://HOST:PORT, "
                             "serial:DEVICE, a serial device nor an existing file.")
    return path
