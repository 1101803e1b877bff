"""Issue #17's mass-aware grasp choice through the Python front end: the object's mass (density
over its volume, or given), the hold check with the SDH's finger torques, and what happens when
the object is three times heavier (a grasp that still holds, or a refusal that says why)."""

import os
from pathlib import Path

import pytest

import affgrasp

SHARED = Path(__file__).resolve().parents[3] / "shared" / "meshes"


def real_mesh(class_name: str, file_name: str) -> Path:
    path = SHARED / class_name / file_name
    if not path.is_file():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{path} is missing (CI needs ../shared/meshes)")
        pytest.skip(f"{path} not present")
    return path


@pytest.fixture(scope="module")
def pipeline():
    return affgrasp.Pipeline()


def test_the_mass_is_the_density_over_the_volume_or_the_one_given(pipeline):
    can = real_mesh("can", "ycb_005_tomato_soup_can.obj")
    r = pipeline.plan(can, "pour")
    load = r.report()["load"]
    assert r.mass_kg == pytest.approx(load["density_kg_m3"] * load["volume_m3"], rel=1e-3)
    assert load["density_kg_m3"] == 1000.0
    assert r.found and 0.0 < r.drive_load <= 1.0
    given = pipeline.plan(can, "pour", mass=0.2)
    assert given.mass_kg == pytest.approx(0.2, rel=1e-4)
    assert given.center_of_mass == pytest.approx(r.center_of_mass, abs=1e-6), "uniform density: the same centre"
    lighter = pipeline.plan(can, "pour", density=500.0)
    assert lighter.mass_kg == pytest.approx(r.mass_kg / 2, rel=1e-3)
    with pytest.raises(affgrasp.PipelineError, match="mass_kg"):
        pipeline.plan(can, "pour", mass=-1.0)
    with pytest.raises(ValueError, match="not both"):
        pipeline.plan(can, "pour", mass=0.2, density=500.0)


@pytest.mark.parametrize("class_name, file_name", [("can", "ycb_005_tomato_soup_can.obj"), ("mug", "ycb-dgrasp_025_mug.obj")])
def test_a_three_times_heavier_object_is_held_or_refused_with_the_reason(pipeline, class_name, file_name):
    mesh = real_mesh(class_name, file_name)
    normal = pipeline.grasp(mesh, "pour")
    assert normal.found and normal.settle.lifted, "the premise: the object at its density is grasped and lifted"
    heavy = pipeline.grasp(mesh, "pour", density=3000.0)
    assert heavy.mass_kg == pytest.approx(3 * normal.mass_kg, rel=1e-3)
    if heavy.found:
        assert heavy.drive_load <= 1.0
        assert heavy.settle.lifted, "a grasp the hold check passes must not be dropped by the lift"
        return
    trials = heavy.report()["physics_trials"]
    if not trials:
        # The search found no grasp the finger drives hold (issue #17: the hold is part of its
        # objective), and the refusal names the drives and the load.
        assert "finger drives hold the object with none" in heavy.reason and "% of their torque limits" in heavy.reason, heavy.reason
        return
    # Candidates the hold check passed were simulated and none held through the whole protocol:
    # each must still have been lifted, what the hold check promises (lift and carry; the
    # protocol's sideways gravity holds are the physics check's), and the run says why.
    assert all(t["lifted"] for t in trials), f"a grasp the hold check passes must not be dropped by the lift: {trials}"
    candidates = trials[-1]["candidate"] + 1
    assert f"none of the {candidates} candidates" in heavy.reason and f"in {len(trials)} simulations" in heavy.reason, heavy.reason
    assert [t["candidate"] for t in trials] == sorted(t["candidate"] for t in trials), f"in the planner's order: {trials}"
