"""`hopper table`: formats, round trip of the printed CSV/JSON, bad input exits 2 with one line."""
import json

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.tables import Table


def run(*args):
    return CliRunner().invoke(main, ["table", *args])


def test_discharge_table_csv_and_json_agree():
    args = ["discharge", "--half-angle", "10:30:10", "--phi-w", "10:20:10"]
    csv_result, json_result = run(*args, "--format", "csv"), run(*args, "--format", "json")
    assert csv_result.exit_code == 0 and json_result.exit_code == 0
    from_csv, from_json = Table.from_csv(csv_result.output), Table.from_json(json_result.output)
    assert from_csv.values == from_json.values and from_json.rows == (10.0, 20.0, 30.0)
    assert from_json.parameters["model"] == "mcjs"


def test_critical_markdown():
    result = run("critical", "--phi", "30:40:10", "--phi-w", "10")
    assert result.exit_code == 0 and "| φ [deg] \\ φ_w [deg] | 10 |" in result.output


@pytest.mark.parametrize("args", [["nonsense"], ["discharge", "--phi", "20:30:5"], ["critical", "--phi-w", "1:2"],
                                  ["discharge", "--format", "xml"],
                                  # an option the table does not read is refused, not ignored
                                  ["critical", "--model", "johanson"], ["critical", "--half-angle", "10"],
                                  ["discharge", "--quantity", "shear"], ["wall-stress", "--model", "johanson"],
                                  ["flow-factor", "--criterion", "existence"],
                                  ["critical", "--geometry", "wedge", "--criterion", "lowest"]])
def test_bad_input_exits_2_with_one_line(args, user_error):
    user_error(run(*args))


def test_a_table_over_its_work_is_one_line_and_exit_2(user_error, monkeypatch):
    """99,789 flow-factor cells, under the old cap of 100,000 cells, took over 130 s: refused before any cell."""
    from hopper import tables

    monkeypatch.setattr(tables, "_grid", lambda *a: pytest.fail("a cell was computed"))
    user_error(run("flow-factor", "--half-angle", "0.1:89.9:0.1", "--phi-w", "0:11:0.1"), "more than 14,634")


def test_discharge_table_takes_the_annulus_k():
    """--annulus-k is the one option for k: the table's values scale by ((1 − k d/D)/(1 − 1.5 d/D))^(5/2)."""
    def values(*extra):
        result = CliRunner().invoke(main, ["table", "discharge", "--half-angle", "10:20:10", "--phi-w", "5:10:5",
                                           "--outlet", "0.05", "--particle-diameter", "0.004", "--json", *extra])
        assert result.exit_code == 0, result.output
        return [v for row in json.loads(result.output)["values"] for v in row]

    ratio = ((1 - 1.0 * 0.004 / 0.05) / (1 - 1.5 * 0.004 / 0.05)) ** 2.5
    assert values("--annulus-k", "1.0") == pytest.approx([v * ratio for v in values()], rel=1e-9)
