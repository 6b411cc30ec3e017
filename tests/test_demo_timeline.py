"""The demo's printed timeline (hooksim_ros.demo.Timeline): a line per status change and a progress line
every 30 simulated minutes, none for a repeat in between."""

from hooksim_ros.demo import Timeline

EPOCH = 1_000_000.0


def test_timeline_prints_changes_and_half_hourly_progress_only() -> None:
    timeline = Timeline(epoch_s=EPOCH)
    lines = [
        timeline.on_advice(0.0, 0, "UNKNOWN", "no estimate", float("nan"), float("nan")),  # before the clock
        timeline.on_advice(EPOCH + 5.0, 0, "UNKNOWN", "no estimate", float("nan"), float("nan")),
        timeline.on_advice(EPOCH + 60.0, 1, "GO", "within", 0.8, 0.7),
        timeline.on_advice(EPOCH + 900.0, 1, "GO", "within", 0.9, 0.8),
        timeline.on_advice(EPOCH + 1800.0, 1, "GO", "within", 0.95, 0.9),
        timeline.on_advice(EPOCH + 1900.0, 2, "NO_GO", "exceeds", 1.1, 1.1),
    ]
    assert lines[0] == "    start  UNKNOWN  no estimate"
    assert lines[1] is None  # the same status a few seconds later: no line
    assert lines[2] == "   00:01  GO       within"
    assert lines[3] is None
    assert lines[4] == "   00:30  GO       (still) Hs 0.95 m, utilisation 90%"
    assert lines[5] == "   00:31  NO_GO    exceeds"
    assert [name for _, name, _ in timeline.changes] == ["UNKNOWN", "GO", "NO_GO"]
    assert timeline.advice_count == 6
