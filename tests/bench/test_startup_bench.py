"""`hopper bench startup` (hopper/bench/startup.py): each command against the baseline run before it in the same
repetition, the ratio the median of those pairs, and the table labelled with its machine and date."""
import re

from hopper.bench import startup


def test_the_ratio_is_the_median_of_the_pairs_and_the_table_says_where_and_when(monkeypatch):
    # the machine slows down threefold in the middle repetition: the pairs keep the ratio at 2
    monkeypatch.setattr(startup, "COMMANDS", {"hopper stress": (["stress"], 0.5)})
    monkeypatch.setattr(startup, "_run", lambda args: (next(walls), 0.1))
    walls = iter([9.9, 0.25, 0.5, 0.75, 1.5, 0.3, 0.6])  # warm-up; (0.25, 0.5), (0.75, 1.5), (0.3, 0.6)
    result = startup.run_startup_bench(repeats=3)
    row = result["results"][0]
    assert row["ratio"] == 2.0 and row["median_time"] == 0.6 and result["baseline_median_time"] == 0.3
    assert row["cpu_ratio"] == 1.0
    text = startup.format_markdown(result)
    assert "| `hopper stress` | 0.60 s | 0.50–1.50 s | 2.00 |" in text and "< 0.5 s" in text
    assert re.search(r"Measured on .+, \d{4}-\d{2}-\d{2}\.$", text)
