"""The shape of the Python API: one signature style everywhere (the object and the task
positional, every option keyword-only in one order), the `Task` / `ObjectClass` literals of the
stub equal to the module's lists, a docstring for every public name of the stub, and training's
labels read from the module."""

import ast
import inspect
import json
import pathlib
import subprocess
import sys
import typing

import affgrasp
import affgrasp._affgrasp as compiled

STUB = pathlib.Path(affgrasp.__file__).with_name("_affgrasp.pyi")
# The order of the options that several calls share.
OPTION_ORDER = ["normals", "seed", "partial", "view_seed", "log", "object_pose", "mass", "density"]
# What each call takes positionally: the object it works on (and the task); the rest are options.
POSITIONAL = {
    "Pipeline.__new__": ["weights"],
    "Pipeline.detect": ["mesh_or_points", "task"],
    "Pipeline.classify": ["mesh_or_points"],
    "Pipeline.plan": ["mesh_or_points", "task"],
    "Pipeline.grasp": ["mesh_or_points", "task"],
    "sample_surface": ["vertices", "faces", "count"],
    "partial_view": ["vertices", "faces", "viewpoint"],
    "ferrari_canny": ["points", "normals"],
    "Dataset.__new__": ["split", "objects_per_class"],
    "PartCrops.__new__": ["split", "objects_per_class"],
    "synth": ["class_name", "seed"],
    "voxel_of": ["points", "origin", "voxel_size"],
}


def callables():
    """Every public function and method of the compiled module, by qualified name."""
    for name, value in vars(compiled).items():
        if name.startswith("_"):
            continue
        if inspect.isbuiltin(value):
            yield name, value
        elif isinstance(value, type) and not issubclass(value, BaseException):
            if value.__text_signature__ is not None:
                yield f"{name}.__new__", value
            for attr, member in vars(value).items():
                if not attr.startswith("_") and callable(member):
                    yield f"{name}.{attr}", member


def parameters(function):
    return [p for p in inspect.signature(function).parameters.values() if p.name not in ("self", "$self", "cls")]


def test_objects_and_tasks_are_positional_and_every_option_is_keyword_only():
    seen = set()
    for name, function in callables():
        params = parameters(function)
        positional = [p.name for p in params if p.kind is not inspect.Parameter.KEYWORD_ONLY]
        keyword = [p for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY]
        assert positional == POSITIONAL.get(name, positional), f"{name}: positional {positional}"
        defaults = [p.name for p in params if p.default is not inspect.Parameter.empty and p.name not in POSITIONAL.get(name, [])]
        assert defaults == [p.name for p in keyword], f"{name}: options {defaults} must all be keyword-only"
        shared = [p.name for p in keyword if p.name in OPTION_ORDER]
        assert shared == sorted(shared, key=OPTION_ORDER.index), f"{name}: options out of order: {shared}"
        seen.add(name)
    assert set(POSITIONAL) <= seen


def test_the_pipeline_methods_share_one_signature():
    p = compiled.Pipeline
    full = ["mesh_or_points", "task", *OPTION_ORDER]
    assert [x.name for x in parameters(p.plan)] == full
    assert [x.name for x in parameters(p.grasp)] == full
    assert [x.name for x in parameters(p.detect)] == full[:-4], "detect writes no log, places nothing on the table, weighs nothing"
    assert [x.name for x in parameters(p.classify)] == ["mesh_or_points", *OPTION_ORDER[:-4]]


def literal_members(alias):
    return [a for member in typing.get_args(alias) for a in typing.get_args(member)]


def stub_tree():
    return ast.parse(STUB.read_text())


def stub_alias(name):
    """The strings of the stub's `name = Literal[...]`."""
    for node in stub_tree().body:
        if isinstance(node, ast.Assign) and [t.id for t in node.targets if isinstance(t, ast.Name)] == [name]:
            return [e.value for e in node.value.slice.elts]
    raise AssertionError(f"no alias {name} in the stub")


def test_task_and_class_literals_are_the_module_lists():
    assert literal_members(affgrasp.Task) == affgrasp.TASKS == stub_alias("Task")
    assert literal_members(affgrasp.ObjectClass) == affgrasp.CLASSES == stub_alias("ObjectClass")
    assert set(affgrasp.SYMMETRIC_CLASSES) == {"bottle", "can", "wine_glass"}
    assert affgrasp.ORIENTATION_BIN_COUNT == 36 and affgrasp.GRID == 50 and affgrasp.DENSE_SURFACE_POINTS == 30000


def test_the_stub_types_tasks_and_classes_as_literals():
    text = STUB.read_text()
    for pattern in ("task: str", "class_name: str", "def task(self) -> str", "def class_name(self) -> str", "list[str]\n\"\"\"The five"):
        assert pattern not in text
    assert "def task(self) -> Task" in text and "def class_name(self) -> ObjectClass" in text
    assert "task: Task" in text and "class_name: ObjectClass" in text


def test_every_public_name_of_the_stub_has_a_docstring():
    missing = []

    def has_doc(body):
        return bool(body) and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)

    def visit(body, prefix):
        for i, node in enumerate(body):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                name = prefix + node.name
                public = not node.name.startswith("_") or node.name in ("__new__", "__len__")
                if public and not has_doc(node.body):
                    missing.append(name)
                if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                    visit(node.body, name + ".")
            elif isinstance(node, (ast.AnnAssign, ast.Assign)) and not prefix:
                target = node.target if isinstance(node, ast.AnnAssign) else node.targets[0]
                if isinstance(target, ast.Name) and not target.id.startswith("_"):
                    following = body[i + 1: i + 2]
                    if not has_doc(following):
                        missing.append(target.id)

    visit(stub_tree().body, "")
    assert not missing, f"no docstring in the stub for {missing}"


PYTHON_DIR = pathlib.Path(__file__).resolve().parents[1]


def test_training_reads_its_labels_from_the_module():
    from train import data, labels

    assert labels.CLASSES == affgrasp.CLASSES and labels.TASKS == affgrasp.TASKS
    assert labels.SYMMETRIC_CLASSES == affgrasp.SYMMETRIC_CLASSES
    assert labels.AFF_LABELS == [*affgrasp.TASKS, "none"] and labels.NONE_LABEL == len(affgrasp.TASKS)
    assert labels.ORIENTATION_BINS == [str(10 * b) for b in range(36)] and labels.GRID == affgrasp.GRID
    assert data.NUM_AFF_LABELS == len(labels.AFF_LABELS)
    # The shipped cards carry exactly these labels.
    weights = PYTHON_DIR.parent / "assets" / "weights"
    aff = json.loads((weights / "aff_cnn.json").read_text())["architecture"]["heads"]
    co = json.loads((weights / "co_cnn.json").read_text())["architecture"]["heads"]
    assert [h["labels"] for h in aff] == [labels.AFF_LABELS]
    assert [h["labels"] for h in co] == [labels.CLASSES, labels.ORIENTATION_BINS]


def test_the_tools_that_need_no_torch_import_without_it():
    """With torch made unimportable, the data streams and the two analysis tools still import."""
    script = ("import sys; sys.modules['torch'] = None\n"
              "import train.labels, train.data, train.quarter_turn_windows, train.mug_handle_views, bench.bench_cnn\n")
    subprocess.run([sys.executable, "-c", script], cwd=PYTHON_DIR, check=True)


def test_no_sys_path_edits_in_the_training_and_benchmark_code():
    for path in [*PYTHON_DIR.glob("train/*.py"), *PYTHON_DIR.glob("bench/*.py")]:
        assert "sys.path" not in path.read_text(), path
