"""Named wall-clock timers: inclusive seconds and own seconds of nested timers."""
import time

from parsph.timing import Timers


def test_nested_timers_split_own_time():
    """A timer opened inside another counts in both ``seconds`` (inclusive) but only in its own
    ``own_seconds``: the outer timer's own seconds are its seconds less the inner's, so own
    seconds add up to the outer's inclusive time (to rounding, 1e-12 s)."""
    t = Timers()
    with t("outer"):
        time.sleep(0.01)
        with t("inner"):
            time.sleep(0.02)
        with t("inner"):
            pass
    d = t.as_dict()
    assert d["inner"]["calls"] == 2 and d["outer"]["calls"] == 1
    assert d["outer"]["seconds"] >= 0.03 and d["inner"]["seconds"] >= 0.02
    assert abs(t.own["outer"] + t.own["inner"] - t.total["outer"]) < 1e-12
    assert t.own["inner"] == t.total["inner"]
    assert t.own["outer"] >= 0.01 - 1e-3 and t.own["outer"] < t.total["outer"] - 0.019
