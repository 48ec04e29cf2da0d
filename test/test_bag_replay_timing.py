"""The replay timing core paces messages by log time on an injected clock; nothing sleeps."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest

from crane_ehs.bag.replay import ReplayScheduler, parse_remaps

LOG_S = [0.0, 0.1, 0.25, 0.25, 1.0]


def _items(times_s=LOG_S, t0_ns=7 * 10**9):
    return [(f'/t{i % 2}', t0_ns + round(t * 1e9), i) for i, t in enumerate(times_s)]


class FakeClock:
    def __init__(self, t: float = 100.0):
        self.t = t

    def __call__(self) -> float:
        return self.t


@pytest.mark.parametrize('rate', [1.0, 2.0, 0.5])
def test_messages_come_out_at_log_time_over_rate(rate):
    clock = FakeClock(100.0)
    items = _items()
    s = ReplayScheduler(lambda: items, rate=rate, clock=clock)
    s.start()
    expected_due = [100.0 + t / rate for t in LOG_S]
    out = []
    for due in sorted(set(expected_due)):
        clock.t = due - 1e-6
        assert s.ready() == []  # nothing is handed out early
        clock.t = due
        batch = s.ready()
        assert batch and all(b.due_s == pytest.approx(due, abs=1e-9) for b in batch)
        out.extend(batch)
    assert [b.payload for b in out] == [p for _, _, p in items]
    assert [b.log_time_ns for b in out] == [t for _, t, _ in items]
    assert s.finished and s.next_due() is None


def test_next_due_tells_when_to_look_again():
    clock = FakeClock(5.0)
    s = ReplayScheduler(lambda: _items(), clock=clock)
    assert s.next_due() == pytest.approx(5.0)
    s.ready()
    assert s.next_due() == pytest.approx(5.1)


def test_a_late_caller_gets_the_overdue_messages_at_once_in_order():
    clock = FakeClock(0.0)
    s = ReplayScheduler(lambda: _items(), clock=clock)
    s.start()
    clock.t = 10.0
    assert [b.payload for b in s.ready(limit=2)] == [0, 1]
    assert [b.payload for b in s.ready()] == [2, 3, 4]


def test_loop_repeats_with_continuous_wall_time():
    clock = FakeClock(0.0)
    s = ReplayScheduler(lambda: _items([0.0, 0.5]), loop=True, clock=clock)
    s.start()
    clock.t = 2.6
    out = s.ready()
    # passes start when the previous pass's last message was due: 0, 0.5 | 0.5, 1.0 | 1.0, ...
    assert [round(b.due_s, 9) for b in out] == [0.0, 0.5, 0.5, 1.0, 1.0, 1.5, 1.5, 2.0, 2.0,
                                                2.5, 2.5]
    assert [b.pass_index for b in out] == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5]
    assert not s.finished


def test_empty_source_finishes_even_with_loop():
    s = ReplayScheduler(list, loop=True, clock=FakeClock())
    assert s.ready() == [] and s.finished


@pytest.mark.parametrize('rate', [0.0, -1.0, float('inf'), float('nan'), True, '2'])
def test_bad_rate_is_a_value_error_naming_it(rate):
    with pytest.raises(ValueError, match='rate'):
        ReplayScheduler(list, rate=rate)


@settings(max_examples=60, deadline=None)
@given(
    gaps_ms=st.lists(st.integers(0, 2000), min_size=1, max_size=40),
    rate=st.floats(0.1, 20.0),
    polls=st.lists(st.floats(0.0, 0.5), min_size=1, max_size=60),
)
def test_every_message_once_in_order_and_never_early(gaps_ms, rate, polls):
    log_ns = []
    t = 3 * 10**9
    for g in gaps_ms:
        t += g * 1_000_000
        log_ns.append(t)
    items = [('/x', ns, k) for k, ns in enumerate(log_ns)]
    clock = FakeClock(50.0)
    s = ReplayScheduler(lambda: items, rate=rate, clock=clock)
    s.start()
    out = []
    for step in polls + [1e9]:
        clock.t += step
        for b in s.ready():
            want = 50.0 + (b.log_time_ns - log_ns[0]) / 1e9 / rate
            assert b.due_s == pytest.approx(want, abs=1e-9)
            assert b.due_s <= clock.t
            out.append(b.payload)
    assert out == list(range(len(items)))


def test_parse_remaps():
    assert parse_remaps(['/a:=/b', ' /c := /d ']) == {'/a': '/b', '/c': '/d'}
    for bad in ['/a', 'a:=/b', '/a:=', '/a=/b']:
        with pytest.raises(ValueError, match='remap'):
            parse_remaps([bad])
