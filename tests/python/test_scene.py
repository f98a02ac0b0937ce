"""Scene, Stroke and validate: reading, editing and writing scenes; their errors are the CLI's."""

import numpy as np
import pytest

import xbsc
from conftest import EXAMPLES, run_cli

# The CLI tests' bar (crates/xbsc-cli/tests/cli_validate.rs): a 200 x 30 rectangle and a marking.
BAR = """{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 400, "height": 200 },
  "strokes": [
    { "id": "bar", "degree": 1,
      "caps": { "start": { "shape": "flat" }, "end": { "shape": "flat" } },
      "points": [
        { "x": 100, "y": 100, "r": [10, 20], "color": ["#ff0000", "#0000ff"] },
        { "x": 300, "y": 100, "r": [10, 20], "color": ["#ff0000", "#0000ff"] }
      ] },
    { "id": "mark", "parent": "bar", "degree": 1,
      "points": [
        { "x": 150, "y": 100, "r": [2, 2], "color": ["#000000", "#000000"] },
        { "x": 250, "y": 100, "r": [2, 2], "color": ["#000000", "#000000"] }
      ] }
  ]
}"""

BROKEN = (
    BAR.replace('"r": [10, 20]', '"r": [-3, 20]')
    .replace('"#0000ff"', '"blue"')
    .replace('"parent": "bar"', '"parent": "bat"')
)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_example_loads_and_writes_back_what_it_read(path, scratch):
    scene = xbsc.Scene.load(path)
    assert xbsc.validate(path) == []
    assert xbsc.validate(scene) == []
    text = scene.to_json()
    again = xbsc.Scene.from_json(text)
    assert again.to_json() == text
    out = scratch / "copy.json"
    scene.save(out)
    assert out.read_text() == text
    line = run_cli("validate", out).stdout
    points = sum(len(s.points) for s in scene.strokes)
    assert f"valid: {len(scene.strokes)} stroke" in line and f" {points} control point" in line


def test_strokes_expose_their_arrays():
    scene = xbsc.Scene.from_json(BAR)
    assert (scene.width, scene.height, scene.background, scene.diffusion) == (400, 200, "#ffffff", "strokes")
    bar, mark = scene.strokes
    assert (bar.id, bar.degree, bar.parent, mark.parent) == ("bar", 1, None, "bar")
    assert bar.points.dtype == np.float64 and bar.points.shape == (2, 2)
    np.testing.assert_array_equal(bar.points, [[100, 100], [300, 100]])
    np.testing.assert_array_equal(bar.radii, [[10, 20], [10, 20]])
    assert bar.colors.shape == (2, 2, 4)
    np.testing.assert_array_equal(bar.colors[0], [[1, 0, 0, 1], [0, 0, 1, 1]])
    assert np.isnan(bar.outer).all()
    assert bar.caps == {"start": {"shape": "flat"}, "end": {"shape": "flat"}}
    assert scene.stroke("mark") is mark
    assert scene.stroke("nope") is None


def test_edits_to_the_arrays_are_saved_and_the_cli_reads_them(scratch):
    scene = xbsc.Scene.from_json(BAR)
    bar = scene.strokes[0]
    bar.points[1, 0] += 50  # in place
    bar.radii = [[12, 20], [12, 20]]  # replaced
    bar.colors[0, 1] = [0, 1, 0, 0.5]
    out = scratch / "edited.json"
    scene.save(out)
    assert "valid: 2 strokes, 4 control points, 1 marking; canvas 400x200" in run_cli("validate", out).stdout
    back = xbsc.Scene.load(out)
    np.testing.assert_array_equal(back.strokes[0].points, [[100, 100], [350, 100]])
    np.testing.assert_array_equal(back.strokes[0].radii, [[12, 20], [12, 20]])
    # 0.5 is written as the nearest 8-bit value, 128/255.
    np.testing.assert_array_equal(back.strokes[0].colors[0, 1], [0, 1, 0, 128 / 255])
    # The CLI measures the edited rectangle: 250 long, 12 + 20 across.
    import json

    geometry = json.loads(run_cli("geometry", out).stdout)
    assert geometry["strokes"][0]["area"]["mesh"] == pytest.approx(250 * 32, rel=1e-12)


def test_a_new_scene_built_in_python_validates_with_the_cli(scratch):
    stroke = xbsc.Stroke(
        "s",
        points=[[50, 40], [60, 80], [50, 120], [60, 160]],
        radii=np.full((4, 2), 10.0),
        colors=np.tile([0.2, 0.4, 0.6, 1.0], (4, 2, 1)),
    )
    scene = xbsc.Scene(200, 200, [stroke], background="#102030")
    scene.save(scratch / "new.json")
    assert "valid: 1 stroke, 4 control points, 0 markings; canvas 200x200" in run_cli("validate", scratch / "new.json").stdout
    scene.strokes.append(xbsc.Stroke("t", stroke.points + 5, stroke.radii, stroke.colors))
    assert len(xbsc.Scene.from_json(scene.to_json()).strokes) == 2


def test_load_reports_every_error_with_the_cli_text(scratch):
    path = scratch / "broken.json"
    path.write_text(BROKEN)
    with pytest.raises(xbsc.SceneError) as caught:
        xbsc.Scene.load(path)
    error = caught.value
    assert isinstance(error, ValueError) and isinstance(error, xbsc.XbscError)
    cli = run_cli("validate", path, check=False)
    assert cli.returncode == 1
    assert str(error) == cli.stderr.rstrip("\n")
    assert ("strokes[1].parent", 'parent "bat" is not the id of any stroke') in error.errors
    assert ("strokes[0].points[0].color[1]", "expected a colour") in [
        (p, m[: len("expected a colour")]) for p, m in error.errors
    ]
    assert len(error.errors) == 5
    assert xbsc.validate(path) == error.errors
    assert xbsc.validate(BROKEN) == error.errors


def test_text_that_is_not_json_is_reported_with_its_position(scratch):
    text = '{\n  "format": "xbsc"\n  "version": 1\n}'
    path = scratch / "garbage.json"
    path.write_text(text)
    with pytest.raises(xbsc.SceneError) as caught:
        xbsc.Scene.load(path)
    assert str(caught.value) == run_cli("validate", path, check=False).stderr.rstrip("\n")
    assert "not valid JSON" in str(caught.value) and "line 3 column 3" in str(caught.value)
    with pytest.raises(xbsc.SceneError) as caught:
        xbsc.Scene.from_json(text)
    assert caught.value.errors[0][0] == ""


def test_a_missing_file_is_named_as_the_cli_names_it(scratch):
    missing = scratch / "no-such-scene.json"
    with pytest.raises(FileNotFoundError) as caught:
        xbsc.Scene.load(missing)
    assert str(caught.value) == run_cli("validate", missing, check=False).stderr.rstrip("\n")
    with pytest.raises(FileNotFoundError):
        xbsc.validate(str(missing))


def test_a_bad_degree_is_named(scratch):
    path = scratch / "degree.json"
    path.write_text(BAR.replace('"degree": 1,\n      "caps"', '"degree": 9,\n      "caps"'))
    with pytest.raises(xbsc.SceneError) as caught:
        xbsc.Scene.load(path)
    assert "strokes[0].degree: degree must be a whole number from 1 to 5, got 9" in str(caught.value)
    assert str(caught.value) == run_cli("geometry", path, check=False).stderr.rstrip("\n")


def test_edits_that_break_the_scene_raise_scene_error_naming_the_place():
    scene = xbsc.Scene.from_json(BAR)
    scene.strokes[0].radii[0, 0] = -3
    scene.strokes[1].colors[1, 0, 2] = 1.5
    scene.strokes[1].parent = "bat"
    with pytest.raises(xbsc.SceneError) as caught:
        scene.to_json()
    paths = [path for path, _ in caught.value.errors]
    assert "strokes[0].points[0].r[0]" in paths
    assert "strokes[1].points[1].color[0]" in paths
    assert "strokes[1].parent" in paths
    assert xbsc.validate(scene) == caught.value.errors
    for call in (lambda: xbsc.render(scene), lambda: xbsc.geometry(scene), lambda: xbsc.deform(scene, squash=0.5)):
        with pytest.raises(xbsc.SceneError):
            call()


def test_wrong_shapes_and_dtypes_name_the_argument_and_the_shape():
    scene = xbsc.Scene.from_json(BAR)
    bar = scene.strokes[0]
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\), got \(3,\)"):
        bar.points = np.zeros(3)
    with pytest.raises(ValueError, match=r"colors must have shape \(N, 2, 4\), got \(2, 2, 3\)"):
        bar.colors = np.zeros((2, 2, 3))
    with pytest.raises(TypeError, match=r"radii must be an array of numbers of shape \(N, 2\)"):
        bar.radii = [["a", "b"]]
    bar.radii = np.ones((3, 2))
    with pytest.raises(ValueError, match=r"strokes\[0\]\.radii must have one row per control point: shape \(2, 2\), got \(3, 2\)"):
        scene.to_json()
    bar.radii = np.ones((2, 2))
    bar.points.resize(4, refcheck=False)  # in place, to one axis
    with pytest.raises(ValueError, match=r"strokes\[0\]\.points must have shape \(N, 2\), got \(4,\)"):
        scene.to_json()
    bar.points = [[100, 100], [300, 100]]
    scene.strokes.append("not a stroke")
    with pytest.raises(TypeError, match=r"scene\.strokes\[2\] must be an xbsc\.Stroke, got str"):
        scene.to_json()
    with pytest.raises(ValueError, match="color_mode must be one of"):
        bar.color_mode = "diagonal"
    with pytest.raises(ValueError, match="#rrggbb"):
        scene.background = "white"
    with pytest.raises(TypeError):
        xbsc.validate(42)


def test_validate_reads_text_and_reports_json_errors():
    [(path, message)] = xbsc.validate("{")
    assert path == "" and "not valid JSON" in message
    assert xbsc.validate(BAR) == []


def test_a_scene_that_cannot_be_written_is_named_as_the_cli_names_it(scratch):
    vase = next(p for p in EXAMPLES if p.name == "vase.json")
    target = scratch / "no-such-folder" / "out.json"
    with pytest.raises(FileNotFoundError) as caught:
        xbsc.Scene.load(vase).save(target)
    # The CLI says the same of its -o option: the folder is named, nothing is created.
    cli = run_cli("deform", vase, "-o", target, "--all", "--squash", "0.5", check=False).stderr
    folder = f"the folder {target.parent} does not exist"
    assert folder in cli
    assert str(caught.value) == f"cannot write {target}: {folder}"
    assert not target.parent.exists()


def test_saving_through_a_link_replaces_its_file_and_keeps_the_link(scratch):
    vase = next(p for p in EXAMPLES if p.name == "vase.json")
    target = scratch / "target.json"
    target.write_text("old")
    link = scratch / "link.json"
    link.symlink_to(target)
    xbsc.Scene.load(vase).save(link)
    assert link.is_symlink()
    assert xbsc.validate(target.read_text()) == []
    assert sorted(p.name for p in scratch.iterdir()) == ["link.json", "target.json"]


def test_saving_to_a_fifo_streams_into_it(scratch):
    import os
    import threading

    vase = next(p for p in EXAMPLES if p.name == "vase.json")
    fifo = scratch / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    xbsc.Scene.load(vase).save(fifo)
    reader.join(timeout=30)
    assert fifo.exists() and not fifo.is_file()
    assert xbsc.validate(received[0]) == []


def test_hidden_and_locked_are_read_written_and_kept():
    text = BAR.replace('"id": "mark",', '"id": "mark", "hidden": true, "locked": true,')
    scene = xbsc.Scene.from_json(text)
    bar, mark = scene.strokes
    assert (bar.hidden, bar.locked, mark.hidden, mark.locked) == (False, False, True, True)
    bar.locked = True
    again = xbsc.Scene.from_json(scene.to_json())
    assert [(s.hidden, s.locked) for s in again.strokes] == [(False, True), (True, True)]
    # Written only when true.
    assert '"hidden"' not in xbsc.Scene.from_json(BAR).to_json()
