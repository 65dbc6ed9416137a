"""Scenario files (phfast.scenario): the examples, the documented format, and
clear errors for bad files."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

import phfast
from phfast import scenario as scn
from phfast.experiments import Scenario, paper_scenario
from phfast.scenario import ScenarioError, load_scenario, loads_scenario

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"

MINIMAL = """
[start]
x = 0
y = 0
heading_deg = 0

[goal]
x = 30
y = 10
heading_deg = 0
"""


def with_obstacle(body: str) -> str:
    return MINIMAL + "\n[[obstacles]]\n" + body + "\n"


def error_of(text: str, source: str = "bad.toml") -> ScenarioError:
    with pytest.raises(ScenarioError) as ei:
        loads_scenario(text, source)
    return ei.value


# ---------------------------------------------------------------------------
# The example files
# ---------------------------------------------------------------------------


def test_paper_example_is_the_paper_scenario():
    sc = load_scenario(EXAMPLES / "paper.toml")
    ref = paper_scenario()
    assert isinstance(sc, Scenario)
    assert sc == ref
    assert sc.name == "paper" and sc.method == "auto"
    assert sc.kappa_max == 0.2 and sc.d_safe == 1.0
    assert sc.start == phfast.Pose.from_degrees(14, 6, 60)
    assert sc.goal == phfast.Pose.from_degrees(17, 40, 60)
    (rect,) = sc.obstacles
    assert isinstance(rect, phfast.Rectangle)
    assert rect.center == (15.5, 23.0) and rect.width == 8.0 and rect.height == 3.0 and rect.angle == 0.0
    r = sc.plan()
    assert r.summary() == ref.plan().summary()
    assert r.feasible


def test_two_obstacles_example():
    sc = load_scenario(str(EXAMPLES / "two_obstacles.toml"))
    assert sc.name == "two obstacles"
    assert sc.method == "waypoint"
    assert sc.options == {"rule": "auto", "objective": "energy"}
    circle, rect = sc.obstacles
    assert isinstance(circle, phfast.Circle) and circle.radius == 3.0
    assert isinstance(rect, phfast.Rectangle) and rect.angle == pytest.approx(math.radians(-30))
    r = sc.plan()
    assert r.feasible, r.reason
    assert r.min_clearance >= sc.d_safe * (1 - 1e-9)
    assert r.max_curvature <= sc.kappa_max * (1 + 1e-12)
    # The plain quintic crosses an obstacle: the example is not trivial.
    assert not sc.plan("direct").feasible


def _toml_blocks(text: str) -> list[str]:
    return re.findall(r"```toml\n(.*?)```", text, flags=re.S)


def _is_swarm_block(block: str) -> bool:
    """The README also documents the swarm format (tests/test_swarm_cli.py
    loads those blocks): a swarm file has vehicles or a formation."""
    return "[[vehicles]]" in block or "[formation]" in block or "vehicles" in block.split("[", 1)[0]


def test_readme_examples_load_and_plan():
    blocks = [b for b in _toml_blocks((EXAMPLES / "README.md").read_text()) if not _is_swarm_block(b)]
    assert len(blocks) >= 2
    for b in blocks:
        sc = loads_scenario(b, "README.md")
        r = sc.plan()
        assert r.path is not None
    full = loads_scenario(blocks[-1])
    assert {type(o) for o in full.obstacles} == {phfast.Circle, phfast.Rectangle, phfast.Polygon}
    assert full.options == {"rule": "tangent", "mode": "paper", "objective": "energy"}


def test_module_docstring_format_loads():
    doc = scn.__doc__
    block = doc.split("Format (units: metres, degrees, 1/m)::", 1)[1].split("Rules:", 1)[0]
    text = "\n".join(line[4:] for line in block.splitlines())
    sc = loads_scenario(text)
    assert sc.name == "paper" and len(sc.obstacles) == 3
    assert sc.options == {"rule": "tangent", "mode": "paper", "objective": "energy", "continuity": "G2",
                          "kappa_rate_max": 0.05}


# ---------------------------------------------------------------------------
# Defaults and accepted forms
# ---------------------------------------------------------------------------


def test_defaults(tmp_path):
    p = tmp_path / "my_case.toml"
    p.write_text(MINIMAL)
    sc = load_scenario(p)
    assert sc.name == "my_case"
    assert sc.method == "auto"
    assert sc.kappa_max is None and sc.d_safe == 0.0
    assert sc.obstacles == () and sc.options == {}
    assert sc.plan().feasible


def test_inline_obstacles_ints_and_clockwise_polygon():
    text = MINIMAL.replace("[start]", 'obstacles = [{ type = "circle", center = [10, 3], radius = 1 },'
                                      ' { type = "polygon", vertices = [[20, 0], [20, 2], [22, 2], [22, 0]] }]\n[start]')
    sc = loads_scenario(text)
    c, poly = sc.obstacles
    assert c.center == (10.0, 3.0) and isinstance(c.radius, float)
    assert isinstance(poly, phfast.Polygon) and len(poly.vertices) == 4


def test_rectangle_angle_is_degrees():
    sc = loads_scenario(with_obstacle('type = "rectangle"\ncenter = [1, 2]\nwidth = 4\nheight = 2\nangle_deg = 90'))
    (r,) = sc.obstacles
    assert r.angle == pytest.approx(math.pi / 2)
    assert sc.start.heading == 0.0


def test_error_type_and_attributes(tmp_path):
    p = tmp_path / "x.toml"
    p.write_text(with_obstacle('type = "circle"\ncenter = [1, 2]\nradius = -1'))
    with pytest.raises(ScenarioError) as ei:
        load_scenario(p)
    e = ei.value
    assert isinstance(e, phfast.InvalidInputError) and isinstance(e, ValueError)
    assert e.source == str(p) and e.key == "obstacles[0].radius" and e.line is None
    assert str(e).startswith(f"{p}: obstacles[0].radius: ")


# ---------------------------------------------------------------------------
# Bad files: the message names the key (and the line for syntax errors)
# ---------------------------------------------------------------------------


def test_syntax_error_names_the_line(tmp_path):
    p = tmp_path / "syntax.toml"
    p.write_text('name = "x"\n\n[start]\nx = \ny = 0\n')
    with pytest.raises(ScenarioError) as ei:
        load_scenario(p)
    e = ei.value
    assert e.line == 4 and e.column is not None
    assert str(p) in str(e) and "line 4" in str(e) and "invalid TOML" in str(e)


def test_duplicate_table_is_a_syntax_error():
    e = error_of(MINIMAL + "\n[start]\nx = 1\n")
    assert e.line is not None and "invalid TOML" in str(e)


BAD = [
    # (text, key named, fragment of the problem)
    (MINIMAL.split("[goal]")[0], "goal", "missing"),
    (MINIMAL.replace("y = 0\n", "", 1), "start.y", "missing"),
    (MINIMAL.replace("heading_deg = 0", "heading = 0", 1), "start.heading", "did you mean 'heading_deg'"),
    ("methd = 'auto'\n" + MINIMAL, "methd", "unknown key"),
    ("kapa_max = 0.2\n" + MINIMAL, "kapa_max", "did you mean 'kappa_max'"),
    (MINIMAL.replace("x = 30", 'x = "30"'), "goal.x", "string '30'"),
    (MINIMAL.replace("x = 30", "x = true"), "goal.x", "boolean"),
    (MINIMAL.replace("x = 30", "x = nan"), "goal.x", "finite"),
    (MINIMAL.replace("x = 30", "x = inf"), "goal.x", "finite"),
    (MINIMAL.replace("x = 30", "x = [30]"), "goal.x", "must be a number"),
    ("kappa_max = '0.2'\n" + MINIMAL, "kappa_max", "must be a number"),
    ("kappa_max = 0\n" + MINIMAL, "kappa_max", "> 0"),
    ("kappa_max = -0.1\n" + MINIMAL, "kappa_max", "> 0"),
    ("d_safe = -1\n" + MINIMAL, "d_safe", ">= 0"),
    ("d_safe = false\n" + MINIMAL, "d_safe", "boolean"),
    ("method = 'waypont'\n" + MINIMAL, "method", "did you mean 'waypoint'"),
    ("method = 3\n" + MINIMAL, "method", "must be a string"),
    ("rule = 'best'\n" + MINIMAL, "rule", "'tangent'"),
    ("mode = 'x'\n" + MINIMAL, "mode", "'chord'"),
    ("objective = 'time'\n" + MINIMAL, "objective", "'length'"),
    ("name = 5\n" + MINIMAL, "name", "must be a string"),
    ("start = 5\n" + MINIMAL.replace("[start]\nx = 0\ny = 0\nheading_deg = 0\n", ""), "start", "must be a table"),
    (MINIMAL.replace("x = 30\ny = 10", "x = 0\ny = 0"), "goal", "coincides"),
    ("obstacles = 3\n" + MINIMAL, "obstacles", "array of tables"),
    ("obstacles = [3]\n" + MINIMAL, "obstacles[0]", "must be a table"),
    (with_obstacle("center = [1, 2]\nradius = 1"), "obstacles[0].type", "missing"),
    (with_obstacle('type = "circel"\ncenter = [1, 2]\nradius = 1'), "obstacles[0].type", "did you mean 'circle'"),
    (with_obstacle('type = 1\ncenter = [1, 2]\nradius = 1'), "obstacles[0].type", "number 1"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]\nraduis = 1'), "obstacles[0].raduis", "did you mean 'radius'"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]'), "obstacles[0].radius", "missing"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]\nradius = -2'), "obstacles[0].radius", "> 0"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]\nradius = 0'), "obstacles[0].radius", "> 0"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]\nradius = "2"'), "obstacles[0].radius", "string"),
    (with_obstacle('type = "circle"\ncenter = [1, 2, 3]\nradius = 2'), "obstacles[0].center", "[x, y] pair"),
    (with_obstacle('type = "circle"\ncenter = [1, "2"]\nradius = 2'), "obstacles[0].center[1]", "string"),
    (with_obstacle('type = "circle"\nradius = 2'), "obstacles[0].center", "missing"),
    (with_obstacle('type = "circle"\ncenter = [1, 2]\nradius = 2\nwidth = 3'), "obstacles[0].width", "unknown key in a circle"),
    (with_obstacle('type = "rectangle"\ncenter = [1, 2]\nwidth = 4'), "obstacles[0].height", "missing"),
    (with_obstacle('type = "rectangle"\ncenter = [1, 2]\nwidth = -4\nheight = 2'), "obstacles[0].width", "> 0"),
    (with_obstacle('type = "rectangle"\ncenter = [1, 2]\nwidth = 4\nheight = 2\nangle = 3'), "obstacles[0].angle", "angle_deg"),
    (with_obstacle('type = "rectangle"\ncenter = [1, 2]\nwidth = 4\nheight = 2\nangle_deg = "3"'), "obstacles[0].angle_deg", "string"),
    (with_obstacle('type = "polygon"'), "obstacles[0].vertices", "missing"),
    (with_obstacle('type = "polygon"\nvertices = [[0, 0], [1, 0]]'), "obstacles[0].vertices", "at least 3"),
    (with_obstacle('type = "polygon"\nvertices = [[0, 0], [1, 0], [1]]'), "obstacles[0].vertices[2]", "[x, y] pair"),
    (with_obstacle('type = "polygon"\nvertices = [[0, 0], [1, 0], [1, true]]'), "obstacles[0].vertices[2][1]", "boolean"),
    (with_obstacle('type = "polygon"\nvertices = [[0, 0], [2, 2], [2, 0], [0, 1]]'), "obstacles[0].vertices", "self-intersecting"),
    (with_obstacle('type = "polygon"\nvertices = [[0, 0], [1, 1], [2, 2]]'), "obstacles[0].vertices", "area"),
    (with_obstacle('type = "polygon"\nvertices = "square"'), "obstacles[0].vertices", "list of [x, y]"),
]


@pytest.mark.parametrize("text,key,fragment", BAD, ids=[f"{i}-{b[1]}" for i, b in enumerate(BAD)])
def test_bad_scenarios(text, key, fragment):
    e = error_of(text)
    assert e.key == key, str(e)
    assert str(e).startswith(f"bad.toml: {key}: "), str(e)
    assert fragment in str(e), str(e)


def test_error_in_second_obstacle_names_its_index():
    text = with_obstacle('type = "circle"\ncenter = [5, 1]\nradius = 1') + '\n[[obstacles]]\ntype = "circle"\n' \
        'center = [9, 3]\nradius = 1\n\n[[obstacles]]\ntype = "circle"\ncenter = [20, 7]\nradius = -1\n'
    e = error_of(text)
    assert e.key == "obstacles[2].radius"


def test_file_errors(tmp_path):
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "missing.toml")
    with pytest.raises(ScenarioError, match="directory"):
        load_scenario(tmp_path)
    p = tmp_path / "latin1.toml"
    p.write_bytes(b'name = "caf\xe9"\n')
    with pytest.raises(ScenarioError, match="UTF-8") as ei:
        load_scenario(p)
    assert ei.value.line == 1


def test_continuity_and_rate_keys():
    text = Path("examples/paper.toml").read_text()
    sc = loads_scenario(text.replace("d_safe = 1.0", 'd_safe = 1.0\ncontinuity = "G1"\nkappa_rate_max = 0.03', 1))
    assert sc.options == {"continuity": "G1", "kappa_rate_max": 0.03}
    for bad, key in [('continuity = "G3"', "continuity"), ("kappa_rate_max = 0", "kappa_rate_max"),
                     ('kappa_rate_max = "x"', "kappa_rate_max")]:
        with pytest.raises(ScenarioError, match=key):
            loads_scenario(text.replace("d_safe = 1.0", f"d_safe = 1.0\n{bad}", 1))
    r = loads_scenario(text.replace("d_safe = 1.0", "d_safe = 1.0\nkappa_rate_max = 0.03", 1)).plan()
    assert r.feasible and r.max_curvature_rate <= 0.03 * (1 + 1e-12) and r.continuity == "G2"
