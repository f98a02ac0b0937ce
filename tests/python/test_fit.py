"""xbsc.fit against the CLI's `xbsc fit` and against the samples it fits."""

import json
import math

import numpy as np
import pytest

import xbsc
from conftest import run_cli


def wave(n=400, noise=0.0, seed=3):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n)
    x = 50 + 400 * t
    y = 200 + 60 * np.sin(2 * math.pi * t)
    pressure = 0.3 + 0.6 * np.sin(math.pi * t)
    tilt_x = np.zeros(n)
    tilt_y = np.zeros(n)
    time = 4.0 * np.arange(n)
    samples = np.stack([x, y, pressure, tilt_x, tilt_y, time], axis=1)
    samples[:, :2] += rng.normal(0.0, noise, (n, 2))
    return samples


def test_fit_matches_the_cli_on_the_same_samples(scratch):
    samples = wave(noise=0.3)
    path = scratch / "samples.json"
    keys = ["x", "y", "pressure", "tiltX", "tiltY", "time"]
    path.write_text(json.dumps({"samples": [dict(zip(keys, map(float, s))) for s in samples]}))
    out = scratch / "out.json"
    run_cli("fit", path, "-o", out, "--width", "2:20", "--id", "wave")
    [cli] = xbsc.Scene.load(out).strokes
    stroke = xbsc.fit(samples, width=(2, 20), id="wave")
    assert stroke.id == "wave" and stroke.degree == cli.degree
    np.testing.assert_array_equal(stroke.points, cli.points)
    np.testing.assert_array_equal(stroke.radii, cli.radii)


def test_the_fitted_skeleton_is_within_the_tolerance_of_the_samples():
    samples = wave(n=1000, noise=0.3)
    stroke = xbsc.fit(samples[:, :2], tolerance=1.0)
    assert 4 <= len(stroke.points) < len(samples) // 10
    scene = xbsc.Scene(600, 400, strokes=[stroke])
    [g] = xbsc.geometry(scene, samples=4000)
    skeleton = g["skeleton"]
    distances = np.min(np.linalg.norm(samples[:, None, :2] - skeleton[None, :, :], axis=2), axis=1)
    assert distances.max() < 1.1


def test_a_tap_is_a_dot_and_bad_samples_name_the_sample():
    dot = xbsc.fit(np.array([[100.0, 100.0, 0.5], [100.0, 100.0, 0.5]]), width=(4, 10))
    assert np.ptp(dot.points[:, 0]) <= 0.5 and np.ptp(dot.points[:, 1]) <= 0.5
    with pytest.raises(xbsc.SceneError) as caught:
        xbsc.fit(np.array([[0.0, 0.0, 0.5], [1.0, 1.0, 2.0]]))
    assert caught.value.errors[0][0] == "samples[1].pressure"
    with pytest.raises(xbsc.SceneError):
        xbsc.fit(np.array([[0.0, 0.0], [np.inf, 1.0]]))
    with pytest.raises(ValueError, match="samples must have shape"):
        xbsc.fit(np.zeros((5, 7)))
    with pytest.raises(ValueError, match="pressure takes"):
        xbsc.fit(wave(), pressure="hard")
    with pytest.raises(ValueError, match="tolerance"):
        xbsc.fit(wave(), tolerance=-1)
