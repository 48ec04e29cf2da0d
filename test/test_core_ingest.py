"""SampleGate: every kind of bad streamed sample is classified and counted exactly."""

import math

import pytest

from crane_ehs.core.ingest import SampleGate, Verdict


def test_sequence_with_every_defect_counts_exactly():
    g = SampleGate(max_gap_s=0.05)
    seq = [
        (0.000, 0.0, 1.0, Verdict.ACCEPT),
        (0.001, 0.001, 1.0, Verdict.ACCEPT),
        (0.001, 0.001, 1.0, Verdict.DUPLICATE),
        (0.0005, 0.0, 1.0, Verdict.REORDERED),
        (0.002, math.nan, 1.0, Verdict.NONFINITE),
        (0.002, 0.002, math.inf, Verdict.NONFINITE),
        (0.002, None, None, Verdict.MISSING_JOINT),
        (None, None, None, Verdict.MALFORMED),
        (0.002, 0.002, 1.0, Verdict.ACCEPT),
        (0.200, 0.2, 1.0, Verdict.RESYNC),
        (0.201, 0.201, 1.0, Verdict.ACCEPT),
    ]
    for t, a, r, want in seq:
        assert g.admit(t, a, r) is want, (t, a, r)
    assert g.counts == {
        'accepted': 4, 'resynced_after_gap': 1, 'rejected_nonfinite': 2,
        'rejected_duplicate_stamp': 1, 'rejected_reordered_stamp': 1,
        'rejected_missing_joint': 1, 'rejected_malformed': 1,
    }
    assert g.rejected == 6 and g.accepted == 5 and g.seen == len(seq)
    assert g.last_t_s == 0.201


def test_nonfinite_stamp_is_rejected_and_bad_gap_parameter_named():
    g = SampleGate()
    assert g.admit(math.nan, 0.0, 0.0) is Verdict.NONFINITE
    assert g.last_t_s is None
    with pytest.raises(ValueError, match=r'max_gap_s = 0.0 is out of range'):
        SampleGate(max_gap_s=0.0)
