"""
The timing core of replay: pace recorded messages on a wall clock, without sleeping.

:class:`ReplayScheduler` maps each message's log time to a due time on an injectable clock::

    due = wall_origin + (log_time - log_origin) / rate

where ``log_origin`` is the first log time of the pass and ``wall_origin`` the clock reading
when the pass started. The caller asks :meth:`ReplayScheduler.ready` for everything due at the
current clock reading (in log-time order) and :meth:`ReplayScheduler.next_due` for when to look
again; a node does this from a timer, a test from a fake clock, so no test ever sleeps. A late
caller gets the overdue messages at once (the schedule is not stretched), as ``ros2 bag play``
does. With ``loop`` the next pass starts when the last message of the previous one was due.

:func:`parse_remaps` reads ``--remap /from:=/to`` rules.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
import math
import time
from typing import Any

__all__ = ['ReplayScheduler', 'Scheduled', 'parse_remaps']


@dataclass(frozen=True)
class Scheduled:
    """
    One message with its due time.

    Attributes
    ----------
    due_s : float
        Clock reading [s] at which it should be published.
    topic : str
        Recorded topic.
    log_time_ns : int
        Recorded log time [ns] (what ``/clock`` should show when it is published).
    payload : Any
        What the source yielded (CDR bytes for the replay node).
    pass_index : int
        0 for the first pass, 1 for the first repetition with ``loop``, ...
    """

    due_s: float
    topic: str
    log_time_ns: int
    payload: Any
    pass_index: int


class ReplayScheduler:
    """
    Pace ``(topic, log_time_ns, payload)`` items by their log time on a wall clock.

    Parameters
    ----------
    source : callable returning an iterable of (topic, log_time_ns, payload)
        Called once per pass; items must come in non-decreasing log time (a bag reader's
        ``messages``); an item earlier than its predecessor is due immediately.
    rate : float
        Playback speed factor, > 0 (2.0 plays twice as fast).
    loop : bool
        Start over when the source is exhausted.
    clock : callable returning float
        Monotonic wall clock [s]; default :func:`time.monotonic`.
    """

    def __init__(
        self,
        source: Callable[[], Iterable[tuple[str, int, Any]]],
        *,
        rate: float = 1.0,
        loop: bool = False,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if isinstance(rate, bool) or not isinstance(rate, (int, float)) \
                or not math.isfinite(rate) or rate <= 0.0:
            msg = f'rate = {rate!r} is outside (0, inf)'
            raise ValueError(msg)
        self.rate = float(rate)
        self.loop = bool(loop)
        self._source = source
        self._clock = clock
        self._iter: Iterator[tuple[str, int, Any]] | None = None
        self._next: Scheduled | None = None
        self._pass = -1
        self._wall_origin = 0.0
        self._log_origin = 0
        self._last_due = 0.0
        self._finished = False
        self._started = False

    # -- state ----------------------------------------------------------------------------
    @property
    def started(self) -> bool:
        """Whether :meth:`start` has run."""
        return self._started

    @property
    def finished(self) -> bool:
        """True once every item (of every pass, without ``loop``) has been handed out."""
        return self._finished

    def start(self, now_s: float | None = None) -> None:
        """Start the first pass at clock reading ``now_s`` (default: the clock now)."""
        self._started = True
        self._begin_pass(self._clock() if now_s is None else float(now_s))

    def _begin_pass(self, wall_origin: float) -> None:
        self._pass += 1
        self._iter = iter(self._source())
        self._wall_origin = wall_origin
        first = next(self._iter, None)
        if first is None:
            # An empty source ends playback even with loop (nothing would ever be due).
            self._next = None
            self._finished = True
            return
        self._log_origin = int(first[1])
        self._next = self._schedule(first)

    def _schedule(self, item: tuple[str, int, Any]) -> Scheduled:
        topic, log_ns, payload = item
        due = self._wall_origin + (int(log_ns) - self._log_origin) / 1e9 / self.rate
        due = max(due, self._last_due)  # never earlier than a message handed out before it
        return Scheduled(due, topic, int(log_ns), payload, self._pass)

    def _advance(self) -> None:
        assert self._iter is not None
        item = next(self._iter, None)
        if item is not None:
            self._next = self._schedule(item)
        elif self.loop and self._pass >= 0:
            self._begin_pass(self._last_due)
        else:
            self._next = None
            self._finished = True

    # -- consumption ----------------------------------------------------------------------
    def next_due(self) -> float | None:
        """Clock reading [s] at which the next item is due; ``None`` when finished."""
        if not self._started:
            self.start()
        return None if self._next is None else self._next.due_s

    def ready(self, now_s: float | None = None, *, limit: int | None = None) -> list[Scheduled]:
        """
        Pop every item due at ``now_s`` (default: the clock now), in log-time order.

        Parameters
        ----------
        now_s : float, optional
            Clock reading [s].
        limit : int, optional
            Hand out at most this many (a caller that must yield to other work between
            batches, e.g. when playback is far behind).
        """
        if not self._started:
            self.start(now_s)
        now = self._clock() if now_s is None else float(now_s)
        out: list[Scheduled] = []
        while self._next is not None and self._next.due_s <= now:
            if limit is not None and len(out) >= limit:
                break
            item = self._next
            out.append(item)
            self._last_due = item.due_s
            self._advance()
        return out

    def __iter__(self) -> Iterator[Scheduled]:
        """All items with their due times, without waiting (for planning and tests)."""
        if not self._started:
            self.start()
        while self._next is not None:
            item = self._next
            self._last_due = item.due_s
            self._advance()
            yield item


def parse_remaps(rules: Iterable[str]) -> dict[str, str]:
    """
    Parse topic remapping rules ``'/from:=/to'``.

    Raises
    ------
    ValueError
        For a rule without ``:=`` or with an empty or relative side.
    """
    out: dict[str, str] = {}
    for rule in rules:
        src, sep, dst = str(rule).partition(':=')
        src, dst = src.strip(), dst.strip()
        if not sep or not src.startswith('/') or not dst.startswith('/'):
            msg = f'remap {rule!r} must look like /from:=/to (absolute topic names)'
            raise ValueError(msg)
        out[src] = dst
    return out
