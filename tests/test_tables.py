"""Design tables: range parsing, values against the models, round trips through CSV and JSON."""
import math

import pytest
from hypothesis import given, settings, strategies as st

from hopper import tables
from hopper.errors import InvalidInput
from hopper.flow import discharge as flow
from hopper.stress.jenike_chart import chart_limit
from hopper.stress.limits import critical_half_angle


@pytest.mark.parametrize("text, values", [("5", [5.0]), ("0:30:10", [0.0, 10.0, 20.0, 30.0]), ("1:2:0.4", [1.0, 1.4, 1.8]),
                                          ("0.1:0.3:0.1", [0.1, 0.2, 0.3])])
def test_parse_range(text, values):
    assert tables.parse_range("x", text) == pytest.approx(values)


@pytest.mark.parametrize("text", ["1:2", "a:b:c", "5:1:1", "0:1:0", "0:1e9:1"])
def test_parse_range_rejects(text):
    with pytest.raises(InvalidInput, match="x"):
        tables.parse_range("x", text)


@pytest.mark.parametrize("text", ["20:20.0000000000005:1e-13", "0:1e-12:1e-14", "45:45.000000000001:1e-13"])
def test_a_step_that_does_not_separate_the_rows_is_refused(text):
    """Steps below the table's resolution gave duplicate rows (20, 20, 20, ...); the message gives a step that works."""
    with pytest.raises(InvalidInput, match="does not separate the values") as info:
        tables.parse_range("x", text)
    start, stop = (float(p) for p in text.split(":")[:2])
    safe = float(str(info.value).split("at least ")[1].split()[0])
    values = tables.parse_range("x", f"{start!r}:{start + 3.5 * safe!r}:{safe!r}")
    labels = [tables.label(v) for v in values]
    assert len(values) == 4 and len(set(labels)) == 4


@given(st.floats(0.0, 90.0), st.floats(1e-9, 10.0))
@settings(max_examples=200, deadline=None)
def test_range_rows_are_distinct_as_printed_or_refused(start, step):
    """Every range the tables accept has rows that differ as printed (Markdown labels), else it is refused."""
    text = f"{start!r}:{min(start + 5 * step, 90.0)!r}:{step!r}"
    try:
        values = tables.parse_range("x", text)
    except InvalidInput as exc:
        assert "does not separate" in str(exc) or "points" in str(exc)
        return
    assert len({tables.label(v) for v in values}) == len(values)


def test_discharge_table_cells_are_the_models_values_and_none_beyond_the_limit():
    t = tables.discharge_table([10.0, 20.0, 60.0], [10.0, 15.0], 25.0, "mcjs")
    assert t.values[1][1] == pytest.approx(flow.dimensionless("mcjs", "cone", 25.0, 15.0, 20.0))
    assert t.values[2] == (None, None)                 # 60° is beyond the mass-flow limit
    j = tables.discharge_table([20.0], [15.0], 25.0, "johanson")
    assert j.values[0][0] == pytest.approx(1 / math.sqrt(4 * math.tan(math.radians(20.0))))


def test_critical_table_and_impossible_pairs():
    t = tables.critical_table([30.0, 40.0], [10.0, 40.0], criterion="existence")
    assert t.values[0][0] == pytest.approx(critical_half_angle(30.0, 10.0))
    assert t.values[0][1] is None and t.values[1][1] is None    # φ_w ≥ φ
    wedge = tables.critical_table([40.0, 20.0], [15.0, 10.0], "wedge")  # Jenike's plane-flow lines, not the field
    assert wedge.values[0][0] == chart_limit(40.0, 15.0, "wedge").critical_half_angle
    assert wedge.values[1] == (None, None) and "25°–60°" in wedge.reasons[1][0]  # φ = 20°: off the charts
    assert t.reasons[0][1].startswith("phi_w = 40° must be smaller") and t.reasons[0][0] is None


def test_the_cone_critical_table_gives_the_lowest_criterion_by_default():
    """By default a cone's θ_c is the spread's lower end (below it every criterion gives mass flow): at φ = 25°,
    φ_w = 15° Arnold–McLean's 40.16°, 6.3° below the existence limit 46.47° (docs/reference.md §3.6); at φ = 40°
    the criteria agree within about half a degree."""
    from hopper.stress.criteria import mass_flow_criteria

    low = tables.critical_table([25.0, 40.0], [15.0, 20.0])
    high = tables.critical_table([25.0, 40.0], [15.0, 20.0], criterion="existence")
    for i, j in ((0, 0), (1, 1)):
        phi, phi_w = (25.0, 40.0)[i], (15.0, 20.0)[j]
        assert low.values[i][j] == pytest.approx(mass_flow_criteria(phi, phi_w).spread[0], abs=0.011)
        assert low.values[i][j] <= high.values[i][j]
    assert high.values[0][0] - low.values[0][0] > 6.0 and high.values[1][1] - low.values[1][1] < 0.5
    assert low.parameters["criterion"] == "lowest" and "every mass-flow criterion" in low.value_label
    with pytest.raises(InvalidInput, match="criterion"):
        tables.critical_table([30.0], [10.0], criterion="jenike")


def test_a_wedge_flow_factor_table_is_blank_beyond_jenikes_plane_flow_line():
    """φ = 25°, φ_w = 15°: Jenike's plane-flow line lies at 43.0° ± 0.3°; beyond it `hopper outlet` refuses the flow
    factor of mass flow (funnel flow), and so does the table, with that reason; inside it the field's ff."""
    from hopper.outlet.arching import flow_factor

    t = tables.flow_factor_table([30.0, 50.0], [15.0], 25.0, "wedge")
    assert t.values[0][0] == pytest.approx(flow_factor(25.0, 15.0, 30.0, "wedge").flow_factor)
    assert t.values[1][0] is None and "beyond Jenike's plane-flow mass-flow limit" in t.reasons[1][0]


def test_the_hourglass_discharge_table_carries_its_limit_caveat():
    """φ = 12° sits 0.5° above the cone hour-glass's limit K = 3/2 (φ = 11.5°): the table says what `discharge`
    says; at φ = 30° nothing."""
    near = tables.discharge_table([20.0], [5.0], 12.0, "hourglass")
    assert "near the theory's limit φ = 11.5°" in near.value_label
    assert "theory's limit" not in tables.discharge_table([20.0], [5.0], 30.0, "hourglass").value_label


def test_wall_stress_table_shear_is_tan_phi_w_times_normal():
    normal = tables.wall_stress_table([10.0, 20.0], [10.0, 20.0], 30.0, quantity="normal")
    shear = tables.wall_stress_table([10.0, 20.0], [10.0, 20.0], 30.0, quantity="shear")
    for i in range(2):
        for j, phi_w in enumerate((10.0, 20.0)):
            assert shear.values[i][j] == pytest.approx(normal.values[i][j] * math.tan(math.radians(phi_w)), rel=1e-6)


def _sample():
    return tables.Table("t", "half_angle_deg", "phi_w_deg", (5.0, 10.5), (1.0, 2.0, 3.0),
                        ((0.1, None, 1 / 3), (2e-12, 5.0, None)), "v", {"phi_deg": 25.0},
                        ((None, "no radial field (made up)", None), (None, None, "φ_w ≥ φ (made up)")))


def test_round_trips():
    t = _sample()
    assert tables.Table.from_json(t.to_json()) == t
    back = tables.Table.from_csv(t.to_csv())  # what made it travels in the CSV's comment lines
    assert (back.rows, back.columns, back.values, back.row_label, back.column_label) == \
        (t.rows, t.columns, t.values, t.row_label, t.column_label)
    assert (back.title, back.value_label, back.parameters) == (t.title, t.value_label, t.parameters)
    bare = "\n".join(line for line in t.to_csv().splitlines() if not line.startswith("#"))
    assert tables.Table.from_csv(bare, title="t").values == t.values  # a grid alone still reads


@settings(max_examples=25, deadline=None)
@given(st.lists(st.lists(st.one_of(st.none(), st.floats(-1e6, 1e6, allow_nan=False)), min_size=2, max_size=2),
                min_size=1, max_size=4))
def test_csv_round_trip_is_exact_for_any_values(cells):
    t = tables.Table("", "a", "b", tuple(float(i) for i in range(len(cells))), (0.5, 1.5), tuple(map(tuple, cells)))
    assert tables.Table.from_csv(t.to_csv()).values == t.values


def test_markdown_shape():
    text = _sample().to_markdown()
    lines = text.splitlines()
    assert lines[2].startswith("| half-angle [deg] \\ φ_w [deg] | 1 | 2 | 3 |") and "—" in lines[4]
    assert len(lines) == 6


# ---------------------------------------------------------------------------------------------- bounded work
def test_each_kind_may_plan_at_most_the_table_time():
    """The cap is in work: max_cells of a kind at its measured cost per cell fits MAX_TABLE_SECONDS, one more not."""
    for kind, cost in tables.CELL_SECONDS.items():
        most = tables.max_cells(kind)
        assert most * cost <= tables.MAX_TABLE_SECONDS < (most + 1) * cost, kind


@pytest.fixture
def no_cells(monkeypatch):
    """Fail the test if a table computes a cell: the refusals must come before any work."""
    def computed(*args, **kwargs):
        raise AssertionError("a cell was computed")

    monkeypatch.setattr(tables, "_grid", computed)
    from hopper.outlet import arching

    monkeypatch.setattr(arching, "flow_factor_grid", computed)


@pytest.mark.parametrize("kind, make", [
    ("critical", lambda rows, cols: tables.critical_table([20.0 + r / 1e3 for r in rows], cols)),
    ("discharge", lambda rows, cols: tables.discharge_table(rows, cols, 30.0)),
    ("wall-stress", lambda rows, cols: tables.wall_stress_table(rows, cols, 30.0)),
    ("flow-factor", lambda rows, cols: tables.flow_factor_table(rows, cols, 30.0)),
])
def test_a_table_over_its_work_is_refused_before_any_cell(no_cells, kind, make):
    columns = [float(c) for c in range(10)]
    rows = [10.0 + 1e-3 * r for r in range(tables.max_cells(kind) // len(columns) + 1)]
    with pytest.raises(InvalidInput, match=f"a {kind} cell takes up to"):
        make(rows, columns)


def test_the_reviews_large_flow_factor_table_and_wedge_design_chart_are_refused(no_cells):
    """99,789 flow-factor cells and 98,890 wedge design-chart cells: both under the old cap of 100,000 cells, both took
    over 130 s."""
    from hopper.charts.design import design_chart

    half_angles = tables.parse_range("half_angle", "0.1:89.9:0.1")
    with pytest.raises(InvalidInput, match="99,789 cells"):
        tables.flow_factor_table(half_angles, tables.parse_range("phi_w", "0:11:0.1"), 30.0)
    with pytest.raises(InvalidInput, match="98,890 cells"):
        design_chart(30.0, "wedge", half_angles, tables.parse_range("phi_w", "0:10.9:0.1"))


@pytest.mark.parametrize("make", [
    lambda: tables.critical_table([30.0], [10.0, 35.0]),  # φ_w ≥ φ: no limit
    lambda: tables.flow_factor_table([20.0, 80.0], [10.0], 30.0),  # 80°: no radial field
    lambda: tables.wall_stress_table([20.0, 80.0], [10.0], 30.0),
    lambda: tables.discharge_table([20.0, 80.0], [10.0], 30.0),
])
def test_the_markdown_caption_names_the_mark_its_empty_cells_show(make):
    """A cell without a value shows MISSING, and the caption that says why names MISSING, not 'none'."""
    text = make().to_markdown()
    body = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert any(f"| {tables.MISSING} " in line + " " for line in body), text
    assert f"{tables.MISSING}: " in text and "none" not in text, text


def test_numpy_axes_become_floats_and_the_json_writes():
    """np.arange axes (numpy ints) made to_json raise TypeError: int64 is not JSON serializable."""
    import json

    import numpy as np

    t = tables.critical_table(np.arange(30, 45, 5), np.arange(0, 20, 5))
    assert all(type(x) is float for x in (*t.rows, *t.columns))
    assert json.loads(t.to_json())["rows"] == [30.0, 35.0, 40.0]
