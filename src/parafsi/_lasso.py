"""Import lasso-python without keeping its side effect on the root logger.

``lasso.logging.get_logger`` calls ``logging.basicConfig`` at import time, which installs a
stderr handler on the root logger of every program that imports lasso. A library must not
configure logging, so the handlers lasso adds are removed again right after the import (the
root logger is left exactly as it was found).

lasso also logs what it cannot read (often with a traceback) through the ``lasso`` loggers;
with no handler installed, Python's last-resort handler would print those to the terminal.
:func:`lasso_notes` collects them during a read so that they become notes of the run.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from types import ModuleType

__all__ = ["lasso_dyna", "lasso_notes"]


class _Collect(logging.Handler):
    def __init__(self) -> None:
        super().__init__(level=logging.DEBUG)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        if record.levelno < logging.WARNING:
            return
        text = " ".join(record.getMessage().split())
        if record.exc_info and record.exc_info[1] is not None:
            err = record.exc_info[1]
            text = f"{text} ({type(err).__name__}: {err})" if text else (
                f"{type(err).__name__}: {err}")
        self.messages.append(f"lasso-python: {text[:300]}")


@contextlib.contextmanager
def lasso_notes(notes: list[str] | None) -> Iterator[None]:
    """Turn lasso-python's log records (warnings, logged tracebacks) into ``notes``.

    Parameters
    ----------
    notes : list of str or None
        Receives one line per record (the message and the exception's type and text, never
        the traceback); None drops them.
    """
    lasso_dyna()
    logger = logging.getLogger("lasso")
    handler = _Collect()
    propagate = logger.propagate
    logger.addHandler(handler)
    logger.propagate = False
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.propagate = propagate
        if notes is not None:
            notes.extend(dict.fromkeys(handler.messages))


def lasso_dyna() -> ModuleType:
    """``lasso.dyna``, imported with the root logger restored afterwards."""
    root = logging.getLogger()
    handlers = list(root.handlers)
    level = root.level
    import lasso.dyna as dyna

    for h in list(root.handlers):
        if h not in handlers:
            root.removeHandler(h)
    root.setLevel(level)
    return dyna
