"""Threads and interruptions: `Pipeline` calls from four threads at once give the serial results,
every heavy call lets other Python threads run, and Ctrl-C stops a long call promptly with
`KeyboardInterrupt`."""

import _thread
import pathlib
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import affgrasp
from scenes import can_on_table

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "assets" / "examples"
WEIGHTS = REPO / "assets" / "weights"
# (bundled example, a task its class affords)
JOBS = [("mug.ply", "pour"), ("knife.ply", "cut"), ("bottle.ply", "pour"), ("hammer.ply", "pound")]
# Ctrl-C must end a call within this long (the work stops at its next planner batch, candidate,
# evaluation item or sample).
PROMPT_S = 2.0


@pytest.fixture(scope="module")
def pipeline():
    return affgrasp.Pipeline()


def document(result):
    """The grasp document without what depends on the clock."""
    d = result.report()
    d.pop("timings_s")
    if d.get("arm"):
        d["arm"].pop("planning_s", None)
    return d


def test_four_threads_at_once_give_the_serial_results(pipeline):
    def run(job):
        name, task = job
        return document(pipeline.grasp(str(EXAMPLES / name), task, seed=1))

    serial = [run(job) for job in JOBS]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(run, JOBS))
    assert parallel == serial
    assert any(d["found"] for d in serial), "at least one bundled object is grasped"


def ticks_during(call):
    """How many loop iterations another Python thread ran while `call` ran on this one."""
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.05)
    before = ticks[0]
    started = time.perf_counter()
    call()
    elapsed = time.perf_counter() - started
    during = ticks[0] - before
    stop.set()
    counter.join()
    return during, elapsed


# A call is long enough to tell whether it releases the GIL once it lasts this long; the inputs
# of the calls whose cost grows with their input are grown until it does, whatever the machine's speed.
LONG_ENOUGH_S = 0.02
MAX_SCALE = 16
# Below this no call can tell: the counting thread may not have been scheduled at all (CPython's
# switch interval is 5 ms). The calls of a fixed cost (a 50³ grid's windows, four CO-CNN passes)
# take 10–30 ms on the 2-core development VM, a few times this.
SCHEDULER_S = 0.005


def heavy_calls(pipeline, tmp_path):
    """The heavy calls whose cost grows with their input, each as a function of how many times
    larger than its smallest input it runs on; and those of a fixed cost."""
    mesh = affgrasp.load_mesh(EXAMPLES / "mug.ply")
    points, _, _ = affgrasp.sample_surface(*mesh, 20000, seed=1)
    grid, _, _ = affgrasp.voxelize(points)
    model = affgrasp.CnnModel.load(WEIGHTS / "aff_cnn.json")
    scene, camera, _ = can_on_table()

    def load_point_cloud(scale):
        cloud = tmp_path / f"big_{scale}.npy"
        np.save(cloud, np.tile(points, (100 * scale, 1)))
        return lambda: affgrasp.load_point_cloud(cloud)

    def cnn_forward(scale):
        grids = (np.random.default_rng(0).random((8 * scale, 50, 50, 50)) < 0.1).astype(np.uint8)
        return lambda: model.forward(grids)

    def voxelize(scale):
        cloud = np.tile(points, (80 * scale, 1))
        return lambda: affgrasp.voxelize(cloud)

    sized = {
        "load_point_cloud": load_point_cloud,
        "sample_surface": lambda scale: lambda: affgrasp.sample_surface(*mesh, 200_000 * scale, seed=2),
        "voxelize": voxelize,
        "cnn_forward": cnn_forward,
        "dataset": lambda scale: lambda: next(iter(affgrasp.Dataset("train", 2 * scale, batch_size=8 * scale))),
        "part_crops": lambda scale: lambda: next(iter(affgrasp.PartCrops("train", 2 * scale, batch_objects=4 * scale))),
    }
    fixed = {
        "extract_windows": lambda: affgrasp.extract_windows(grid),
        "detect": lambda: pipeline.detect(mesh, "pour"),
        "classify": lambda: pipeline.classify(mesh),
        "plan": lambda: pipeline.plan(mesh, "pour", seed=1),
        "grasp": lambda: pipeline.grasp(mesh, "pour", seed=1),
        "grasp_scene": lambda: pipeline.grasp_scene(scene, "pour", camera_pose=(tuple(camera), (0.0, 0.0, 0.0, 1.0))),
        "bench_planner": lambda: affgrasp.bench_planner(instances=1, rotations=1, ablations=False),
    }
    return sized, fixed


@pytest.mark.parametrize("name", [
    "load_point_cloud", "sample_surface", "voxelize", "extract_windows", "cnn_forward", "detect", "classify", "plan",
    "grasp", "grasp_scene", "dataset", "part_crops", "bench_planner",
])
def test_every_heavy_call_lets_another_python_thread_run(pipeline, name, tmp_path):
    sized, fixed = heavy_calls(pipeline, tmp_path)

    scale = 1
    during, elapsed = ticks_during(sized[name](scale) if name in sized else fixed[name])
    while name in sized and elapsed < LONG_ENOUGH_S and scale < MAX_SCALE:
        scale *= 4
        during, elapsed = ticks_during(sized[name](scale))
    assert elapsed > SCHEDULER_S, f"{name} took {elapsed:.4f} s at scale {scale}: too short an input to tell"
    # A thread holding the GIL for the whole call would let the counter run only at the call's
    # edges; released, the counter runs its tens of thousands of iterations per millisecond.
    assert during > 50_000 * elapsed, f"{name}: {during} iterations in {elapsed:.3f} s"


def interrupted_after(delay_s, call):
    """Runs `call` with a Ctrl-C arriving after `delay_s`; returns the seconds from the Ctrl-C to
    the KeyboardInterrupt, failing if the call ended first."""
    sent = []

    def ctrl_c():
        sent.append(time.perf_counter())
        _thread.interrupt_main()

    returned = []
    timer = threading.Timer(delay_s, ctrl_c)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
            # A call that ended before the Ctrl-C: let it land here, outside the call.
            returned.append(True)
            time.sleep(delay_s + 5)
    finally:
        timer.cancel()
    assert sent and not returned, "the call ended before the Ctrl-C arrived"
    return time.perf_counter() - sent[0]


@pytest.mark.parametrize("name", ["evaluate", "bench_grasp", "dataset", "grasp"])
def test_ctrl_c_stops_a_long_call_promptly_with_keyboard_interrupt(pipeline, name):
    mesh = affgrasp.load_mesh(EXAMPLES / "mug.ply")
    calls = {
        # Minutes at these sizes; stopped at the next evaluation item or benchmark run.
        "evaluate": (1.0, lambda: affgrasp.evaluate(WEIGHTS, objects_per_class=200, affordance_objects_per_class=40)),
        "bench_grasp": (1.0, lambda: affgrasp.bench_grasp(instances=3, seeds=2, arm_ablation=False)),
        # One batch of 4000 objects (seconds even on a fast machine): stopped at the next sample.
        "dataset": (0.5, lambda: next(iter(affgrasp.Dataset("train", 2000, batch_size=4000)))),
        # About a second: stopped at the next planner batch or candidate.
        "grasp": (0.15, lambda: pipeline.grasp(mesh, "pour", seed=3)),
    }
    delay, call = calls[name]
    latency = interrupted_after(delay, call)
    print(f"{name}: KeyboardInterrupt {latency:.3f} s after Ctrl-C")
    assert latency < PROMPT_S, f"{name}: KeyboardInterrupt came {latency:.2f} s after Ctrl-C"
    # The pipeline still works after an interrupted call.
    assert pipeline.classify(mesh).class_name == "mug"


def test_regression_a_dataset_batch_stopped_by_ctrl_c_is_made_again_not_skipped():
    # A batch of 400 objects takes some 0.6 s on the 2-core VM, far longer than the delay on any machine.
    stopped = iter(affgrasp.Dataset("train", 200, batch_size=400, shuffle=False))
    interrupted_after(0.02, lambda: next(stopped))
    first = next(iter(affgrasp.Dataset("train", 200, batch_size=400, shuffle=False)))
    again = next(stopped)
    for key in ("classes", "orientations", "instances", "grids"):
        assert np.array_equal(again[key], first[key]), f"{key}: the stopped batch is made again, not skipped"
