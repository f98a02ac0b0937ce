"""xbsc.animate and Scene.at against `xbsc animate`: the same frames, pixel for pixel; the
animation kept through load and save; bad requests raise with the CLI's messages."""

import json

import numpy as np
import pytest

import xbsc
from conftest import ROOT, read_png, run_cli

BOUNCE = ROOT / "examples" / "vase-bounce.json"


def test_every_frame_is_the_cli_frame(tmp_path):
    scene = xbsc.Scene.load(BOUNCE)
    assert len(scene.frame_times) == 24
    assert scene.frame_times[5] == 5 / 24
    run_cli("animate", BOUNCE, "-o", tmp_path / "frames", "--width", "120", "--mode", "flat")
    frames = xbsc.animate(scene, width=120)
    assert len(frames) == 24
    for k, (time, image) in enumerate(frames):
        assert time == k / 24
        expected = read_png(tmp_path / "frames" / f"frame-{k:04d}.png")
        assert image.shape == (120, 120, 4)
        assert np.array_equal(image, expected), f"frame {k}"
    assert len(frames) == 0


def test_chosen_times_and_diffused_frames_match_the_cli(tmp_path):
    scene = xbsc.Scene.load(BOUNCE)
    t = 0.5
    run_cli("animate", BOUNCE, "-o", tmp_path / "one", "--width", "90", "--mode", "diffuse",
            "--from", t, "--to", t)
    [(time, image)] = list(xbsc.animate(scene, times=[t], mode="diffuse", width=90))
    assert time == t
    assert np.array_equal(image, read_png(tmp_path / "one" / "frame-0000.png"))


def test_the_scene_at_a_time_is_the_cli_frame_scene(tmp_path):
    scene = xbsc.Scene.load(BOUNCE)
    run_cli("animate", BOUNCE, "-o", tmp_path / "frames", "--width", "60", "--scenes")
    at = scene.at(12 / 24)
    assert at.frame_times == []
    cli = json.loads((tmp_path / "frames" / "frame-0012.json").read_text())
    assert json.loads(at.to_json()) == cli


def test_the_animation_survives_load_and_save(tmp_path):
    scene = xbsc.Scene.load(BOUNCE)
    assert "animated 1 s at 24 fps" in repr(scene)
    scene.save(tmp_path / "again.json")
    again = json.loads((tmp_path / "again.json").read_text())
    original = json.loads(xbsc.Scene.from_json(BOUNCE.read_text()).to_json())
    assert again == original
    assert again["version"] == 2 and len(again["animation"]["tracks"]) == 12


def test_bad_requests_raise():
    scene = xbsc.Scene.load(ROOT / "examples" / "vase.json")
    with pytest.raises(ValueError, match="the scene has no animation"):
        xbsc.animate(scene)
    # A still scene at any time is itself.
    [(_, image)] = list(xbsc.animate(scene, times=[3.0], width=50))
    assert np.array_equal(image, xbsc.render(scene, mode="flat", width=50))
    with pytest.raises(ValueError, match=r"times\[1\] must be a finite number"):
        xbsc.animate(scene, times=[0.0, float("nan")])
    bounce = xbsc.Scene.load(BOUNCE)
    # Deleting a stroke the tracks name breaks the scene: SceneError names the track.
    bounce.strokes = []
    with pytest.raises(xbsc.SceneError, match=r"animation\.tracks\[0\]\.stroke: no stroke has the id \"vase\""):
        xbsc.animate(bounce)
    document = json.loads(BOUNCE.read_text())
    document["animation"]["tracks"].append({"stroke": "ground", "point": 0, "property": "r1",
        "keys": [{"time": 0, "value": 0, "easing": [0.5, -3, 0.7, 1]}, {"time": 1, "value": 4}]})
    overshoot = xbsc.Scene.from_json(json.dumps(document))
    frames = xbsc.animate(overshoot, width=40)
    next(frames)
    with pytest.raises(xbsc.AnimationError, match=r"^at 0\.041\d* s: strokes\[0\]\.points\[0\]\.r\[0\]"):
        next(frames)
    with pytest.raises(xbsc.AnimationError):
        overshoot.at(0.25)
