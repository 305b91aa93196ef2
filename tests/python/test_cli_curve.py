"""``thinwall curve``: the nonlinear pinch curve of a map's vertex or grasp, printed, as JSON and as
a PNG; bad input gives one-line errors and exit code 1."""
import json

import numpy as np
import pytest

from thinwall.cli import main
from thinwall.stiffness_map import StiffnessMap


@pytest.fixture(scope="module")
def cylinder_map(tmp_path_factory):
    out = tmp_path_factory.mktemp("curve") / "cyl.twmap"
    assert main(["stiffness", "builtin:cylinder", "--target-edge", "5mm", "--quiet", "-o", str(out)]) == 0
    return out


def test_curve_of_a_grasp_prints_and_draws_linear_and_nonlinear(cylinder_map, tmp_path, capsys):
    png = tmp_path / "curve.png"
    assert main(["curve", str(cylinder_map), "--grasp", "0", "--force", "5N", "--force-max", "6N",
                 "--steps", "6", "--png", str(png)]) == 0
    out = capsys.readouterr().out
    assert "pinch curve at vertex" in out and "linear s(x)" in out and "at F_G 5 N" in out
    assert png.read_bytes().startswith(b"\x89PNG")


def test_curve_json_matches_the_map_stiffness(cylinder_map, capsys):
    smap = StiffnessMap.load(cylinder_map)
    vertex = int(np.nanargmin(np.where(np.isfinite(smap.stiffness), smap.stiffness, np.nan)))
    assert main(["curve", str(cylinder_map), "--vertex", str(vertex), "--force-max", "2N",
                 "--steps", "4", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["vertex"] == vertex and document["partner"] == int(smap.antipode[vertex])
    assert document["linear_stiffness"] == pytest.approx(smap.stiffness[vertex], rel=1e-9)
    assert document["force"][-1] == pytest.approx(2.0)


def test_bad_input_gives_one_line_errors(cylinder_map, tmp_path, capsys):
    assert main(["curve", str(cylinder_map), "--vertex", "999999"]) == 1
    err = capsys.readouterr().err
    assert "--vertex 999999 is not a vertex" in err and err.count("\n") == 1
    assert main(["curve", str(cylinder_map), "--grasp", "-1"]) == 1
    assert "--grasp -1" in capsys.readouterr().err
    assert main(["curve", str(cylinder_map), "--vertex", "0", "--force=-2N"]) == 1
    assert "must be positive" in capsys.readouterr().err
    assert main(["curve", str(tmp_path / "absent.twmap"), "--vertex", "0"]) == 1
    assert "absent.twmap" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # argparse: one of --vertex / --grasp is required
        main(["curve", str(cylinder_map)])


def test_a_map_with_a_thickness_field_needs_the_thickness(tmp_path, capsys):
    out = tmp_path / "bottle.twmap"
    assert main(["stiffness", "builtin:bottle", "--target-edge", "6mm", "--quiet", "-o", str(out)]) == 0
    assert main(["curve", str(out), "--vertex", "100"]) == 1
    assert "thickness varies" in capsys.readouterr().err
