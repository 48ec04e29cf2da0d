"""
Admission of streamed motion samples before they reach a physics core.

A harvester fed from a live encoder stream (or a recording of one) sees bad samples: NaN or
infinite values, stamps that repeat or go backwards (reordered delivery), missing joints, and
gaps (a dropped connection). :class:`SampleGate` classifies every sample, counts each kind of
rejection and tells the caller when a gap requires resynchronising the interpolation. It holds
no physics and no ROS types, so the node and the offline ``analyze`` path share it.
"""

from __future__ import annotations

import dataclasses
from enum import Enum
import math

__all__ = ['SampleGate', 'Verdict']


class Verdict(str, Enum):
    """Outcome of :meth:`SampleGate.admit`."""

    ACCEPT = 'accepted'
    #: Accepted, but it follows a gap: the caller must resynchronise before using it.
    RESYNC = 'resynced_after_gap'
    NONFINITE = 'rejected_nonfinite'
    DUPLICATE = 'rejected_duplicate_stamp'
    REORDERED = 'rejected_reordered_stamp'
    MISSING_JOINT = 'rejected_missing_joint'
    #: The message could not be read at all (``t_s`` is ``None``).
    MALFORMED = 'rejected_malformed'


@dataclasses.dataclass
class SampleGate:
    """
    Classify and count streamed ``(t, angle, rate)`` samples.

    Parameters
    ----------
    max_gap_s : float
        A sample arriving more than this after the last accepted one [s] is accepted as a
        new starting point (:attr:`Verdict.RESYNC`): the interval across the gap is not
        integrated, because the motion inside it is unknown.
    """

    max_gap_s: float = 0.1
    last_t_s: float | None = None
    #: Samples classified so far (accepted or not).
    seen: int = 0
    counts: dict[str, int] = dataclasses.field(
        default_factory=lambda: {v.value: 0 for v in Verdict}
    )

    def __post_init__(self) -> None:
        if not (math.isfinite(self.max_gap_s) and self.max_gap_s > 0.0):
            msg = f'max_gap_s = {self.max_gap_s!r} is out of range; allowed: (0, inf) s'
            raise ValueError(msg)

    def admit(self, t_s: float | None, angle_rad: float | None,
              rate_rad_per_s: float | None) -> Verdict:
        """
        Classify one sample and count it; ``None`` angle or rate means the joint was absent,
        ``None`` stamp that the message could not be read.

        Returns
        -------
        Verdict
            ``ACCEPT`` or ``RESYNC`` for usable samples, a ``rejected_*`` verdict otherwise.
        """
        if t_s is None:
            verdict = Verdict.MALFORMED
        elif angle_rad is None or rate_rad_per_s is None:
            verdict = Verdict.MISSING_JOINT
        elif not (math.isfinite(t_s) and math.isfinite(angle_rad)
                  and math.isfinite(rate_rad_per_s)):
            verdict = Verdict.NONFINITE
        elif self.last_t_s is None:
            verdict = Verdict.ACCEPT
        elif t_s == self.last_t_s:
            verdict = Verdict.DUPLICATE
        elif t_s < self.last_t_s:
            verdict = Verdict.REORDERED
        elif t_s - self.last_t_s > self.max_gap_s:
            verdict = Verdict.RESYNC
        else:
            verdict = Verdict.ACCEPT
        self.counts[verdict.value] += 1
        self.seen += 1
        if verdict in (Verdict.ACCEPT, Verdict.RESYNC):
            self.last_t_s = t_s
        return verdict

    @property
    def rejected(self) -> int:
        """Total number of rejected samples."""
        return sum(n for k, n in self.counts.items() if k.startswith('rejected'))

    @property
    def accepted(self) -> int:
        """Total number of usable samples (including those after a gap)."""
        return self.counts[Verdict.ACCEPT.value] + self.counts[Verdict.RESYNC.value]
