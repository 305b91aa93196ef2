"""Solid walls on the real scans (issue 15; skipped when ../shared/assets is absent): every YCB
cup, the bowl and the mug are solid-walled and >= 90 % of the outer-face vertices that have a
partner pair across the cavity (partner farther than 10 mm); the bottles and the robosuite meshes
stay single surfaces with no INNER flags. Prints a table (pytest -s)."""
import os
from pathlib import Path

import numpy as np
import pytest

from thinwall import Mesh, Model
from thinwall.stiffness_map import INNER
from thinwall.walls import WALL_CLASSES

# ../shared/assets beside the checkout, or THINWALL_ASSETS (a worktree one level deeper)
ASSETS = Path(os.environ.get("THINWALL_ASSETS",
                             Path(__file__).resolve().parents[2].parent / "shared" / "assets")).resolve()
pytestmark = pytest.mark.skipif(not (ASSETS / "MANIFEST.md").is_file(),
                                reason=f"{ASSETS} is absent (third-party assets are not shipped)")
CONTAINERS = [f"ycb_065-{c}_cups" for c in "abcdefghij"] + ["ycb_024_bowl", "ycb_025_mug"]
SINGLE = ["ycb_021_bleach_cleanser", "ycb_006_mustard_bottle", "ycb_022_windex_bottle"]
ROWS = []


def load(name):
    path = ASSETS / "objects" / name / "nontextured.stl"
    if not path.is_file():
        pytest.skip(f"{path} is absent")
    return Mesh.load(path, target_edge=0.003)  # the scans are in metres; remeshed at 3 mm


def row(name, walls, width=float("nan"), across=float("nan")):
    shares = " ".join(f"{100 * walls.shares[c]:5.1f}" for c in WALL_CLASSES)
    return (f"{name:24} {shares}  {1e3 * walls.median:6.2f}  {1e3 * width:7.1f}  "
            f"{100 * across:6.1f}")


@pytest.mark.parametrize("name", CONTAINERS)
def test_containers_pair_across_the_cavity(name):
    """>= 90 % of the paired outer-face vertices have their partner farther than 10 mm."""
    mesh = load(name)
    walls = mesh.walls()
    assert walls.solid_walled, walls.summary
    model = Model(mesh, thickness=4e-4)
    assert model.info["surface"] == "midsurface"
    smap = model.stiffness_map()
    contact = (smap.flags & INNER) == 0
    partner = smap.antipode
    paired = contact & (partner >= 0)
    width = np.linalg.norm(mesh.vertices[paired] - mesh.vertices[partner[paired]], axis=1)
    across = float(np.mean(width > 0.01))
    ROWS.append(row(name, walls, float(np.median(width)), across))
    assert across >= 0.9, f"{name}: {100 * across:.1f} % across"
    assert paired.sum() > 0.6 * contact.sum()  # the rest: the base underside, whose ray leaves by the opening
    assert not np.any(smap.flags[partner[paired]] & INNER)


@pytest.mark.parametrize("name", SINGLE)
def test_bottles_stay_single_surfaces(name):
    """A bottle scan is one closed surface: no solid wall, an as-is model, no INNER flag."""
    mesh = load(name)
    walls = mesh.walls()
    ROWS.append(row(name, walls))
    assert not walls.solid_walled, walls.summary
    model = Model(mesh, thickness=4e-4)
    assert model.info["surface"] == "as_is" and model.info["inner_vertices"] == 0


def test_robosuite_meshes_stay_single_surfaces():
    """The robosuite meshes (bottle, can, milk) are single surfaces."""
    paths = sorted((ASSETS / "objects").glob("robosuite_*/*.stl")) + sorted((ASSETS / "objects").glob("robosuite_*/*.obj"))
    assert paths
    for path in paths:
        walls = Mesh.load(path).walls()
        ROWS.append(row(str(path.relative_to(ASSETS / "objects")), walls))
        assert not walls.solid_walled, f"{path}: {walls.summary}"


def test_print_table():
    """Prints object, class shares (% of area), median wall (mm), median pinch width (mm)."""
    header = f"{'object':24} " + " ".join(f"{c:>5}" for c in WALL_CLASSES) + "  wall_mm  pinch_mm  across_%"
    print("\n" + "\n".join([header] + ROWS))
