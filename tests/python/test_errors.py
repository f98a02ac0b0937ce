"""Errors: every failure the CLI reports is an exception of a documented class with the CLI's
text; wrong arguments are TypeError or ValueError; no bad input makes Rust panic."""

import numpy as np
import pytest

import xbsc
from conftest import EXAMPLES, run_cli

VASE = next(p for p in EXAMPLES if p.name == "vase.json")
EYE = next(p for p in EXAMPLES if p.name == "eye.json")


def cli_error(*args):
    done = run_cli(*args, check=False)
    assert done.returncode == 1, done.stderr
    return done.stderr.rstrip("\n")


@pytest.mark.parametrize(
    "cli_args, options",
    [
        (["--mode", "sketch"], dict(mode="sketch")),
        (["--width", "0"], dict(width=0)),
        (["--scale=-2"], dict(scale=-2.0)),
        (["--scale", "100"], dict(scale=100.0)),
    ],
)
def test_render_errors_carry_the_cli_text(cli_args, options, scratch):
    expected = cli_error("render", EYE, "-o", scratch / "never.png", *cli_args)
    with pytest.raises(xbsc.RenderError) as caught:
        xbsc.render(xbsc.Scene.load(EYE), **options)
    # The CLI puts `xbsc render: ` and, for errors about the scene, its file name in front.
    prefix = "xbsc render: "
    assert expected.startswith(prefix)
    rest = expected[len(prefix) :]
    assert rest in (str(caught.value), f"{EYE}: {caught.value}")
    assert not (scratch / "never.png").exists()


@pytest.mark.parametrize(
    "cli_args, options",
    [
        (["--stroke", "jug", "--squash", "0.5"], dict(strokes=["jug"], squash=0.5)),
        (["--all", "--squash", "0.5", "--lock", "vase:10:1"], dict(squash=0.5, lock=[("vase", 10, 1)])),
        (["--all", "--squash", "0.5", "--fix", "vase:12"], dict(squash=0.5, fix=[("vase", 12)])),
        (["--all", "--squash", "0.5", "--lock", "band-belly:1:1"], dict(squash=0.5, lock=[("band-belly", 1, 1)])),
        (["--all", "--squash", "0.5", "--method", "anneal", "--rate", "-1"], dict(squash=0.5, method="anneal", rate=-1.0)),
        (["--all", "--squash", "0.5", "--method", "anneal", "--iterations", "0"], dict(squash=0.5, method="anneal", iterations=0)),
        (
            ["--all", "--squash", "0.6"] + [a for p in range(10) for s in (1, 2) for a in ("--lock", f"vase:{p}:{s}")],
            dict(squash=0.6, lock=[("vase", p, s) for p in range(10) for s in (1, 2)]),
        ),
    ],
)
def test_deform_errors_carry_the_cli_text(cli_args, options, scratch):
    expected = cli_error("deform", VASE, "-o", scratch / "never.json", *cli_args)
    with pytest.raises(xbsc.DeformError) as caught:
        xbsc.deform(xbsc.Scene.load(VASE), **options)
    assert expected == f"xbsc deform: {caught.value}"


@pytest.mark.parametrize(
    "options, words",
    [
        (dict(squash=1.5), "squash takes a factor with 0 < F <= 1"),
        (dict(stretch=0.0), "stretch takes a finite factor"),
        (dict(), "give one of squash=F or stretch=F"),
        (dict(squash=0.5, stretch=2.0), "give one of"),
        (dict(squash=0.5, axis="z"), "axis takes"),
        (dict(squash=0.5, pivot=(float("nan"), 1.0)), "pivot takes"),
        (dict(squash=0.5, seed=3), 'seed applies to method="anneal" only'),
        (dict(squash=0.5, lock=[("vase", 1, 3)]), "the side must be 1 or 2"),
        (dict(squash=0.5, fix=[("vase", -1)]), "index must be a whole number from 0"),
        (dict(squash=0.5, method="newton"), 'method must be "exact" or "anneal"'),
        (dict(squash=0.5, area="ink"), 'area must be "region" or "mesh"'),
    ],
)
def test_bad_deform_options_are_value_errors(options, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
        xbsc.deform(xbsc.Scene.load(VASE), **options)


def test_diffuse_errors():
    with pytest.raises(xbsc.DiffuseError, match="no fixed pixel"):
        xbsc.diffuse(np.zeros((8, 8, 4), dtype=np.uint8))
    values = np.zeros((4, 5, 3))
    mask = np.zeros((4, 5), dtype=bool)
    mask[0, 0] = mask[3, 4] = True
    values[3, 4, 1] = np.nan
    with pytest.raises(xbsc.DiffuseError, match=r"fixed pixel \(4, 3\) channel 1 is not a finite number"):
        xbsc.diffuse(values, mask)
    with pytest.raises(xbsc.DiffuseError, match="solve options"):
        xbsc.diffuse(np.full((2, 2, 4), 255, dtype=np.uint8), tolerance=-1.0)
    with pytest.raises(xbsc.DiffuseError, match="grid size 0x4"):
        xbsc.diffuse(np.zeros((4, 0, 4), dtype=np.uint8))


def test_diffuse_shape_and_dtype_errors():
    with pytest.raises(TypeError, match=r"without a mask must be a uint8 \(H, W, 4\) image.*got dtype float64"):
        xbsc.diffuse(np.zeros((4, 4, 4)))
    with pytest.raises(ValueError, match=r"constraints must have shape \(H, W, 4\), got \(4, 4, 3\)"):
        xbsc.diffuse(np.zeros((4, 4, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match=r"constraints must have shape \(H, W, 3\) or \(H, W, 4\), got \(4, 4\)"):
        xbsc.diffuse(np.zeros((4, 4)), np.ones((4, 4), dtype=bool))
    with pytest.raises(TypeError, match=r"mask must be a bool array of shape \(4, 4\).*got dtype int64"):
        xbsc.diffuse(np.zeros((4, 4, 3)), np.ones((4, 4), dtype=np.int64))
    with pytest.raises(ValueError, match=r"mask must have the shape of the constraints' first two axes, \(4, 4\), got \(4, 5\)"):
        xbsc.diffuse(np.zeros((4, 4, 3)), np.ones((4, 5), dtype=bool))
    with pytest.raises(TypeError, match="constraints must be an array of numbers"):
        xbsc.diffuse([["a"]], np.ones((1, 1), dtype=bool))


def test_render_and_geometry_argument_errors():
    scene = xbsc.Scene.load(EYE)
    with pytest.raises(ValueError, match="give width or scale, not both"):
        xbsc.render(scene, width=10, scale=1.0)
    with pytest.raises(ValueError, match="width must be a whole number of pixels"):
        xbsc.render(scene, width=-5)
    for samples in (1, 0, -3, 10**7):
        with pytest.raises(ValueError, match="samples must be from 2"):
            xbsc.geometry(scene, samples=samples)
    for tolerance in (0.0, float("nan"), -1.0):
        with pytest.raises(ValueError, match="tolerance must be"):
            xbsc.geometry(scene, tolerance=tolerance)


def _hostile_calls():
    scene = lambda: xbsc.Scene.load(VASE)
    empty = xbsc.Scene(10, 10)
    huge = xbsc.Scene(1e9, 1e9)
    def broken_stroke():
        s = scene()
        s.strokes[0].points = np.full((10, 2), np.inf)
        return s
    def no_points():
        s = scene()
        s.strokes[0].points = np.zeros((0, 2))
        s.strokes[0].radii = np.zeros((0, 2))
        s.strokes[0].colors = np.zeros((0, 2, 4))
        s.strokes[0].outer = np.zeros((0, 2, 4))
        return s
    return [
        lambda: xbsc.Scene.from_json(""),
        lambda: xbsc.Scene.from_json("[]"),
        lambda: xbsc.Scene.from_json("{" * 10000),
        lambda: xbsc.Scene.from_json('{"format": "xbsc", "version": 1e400}'),
        lambda: xbsc.render(huge),
        lambda: xbsc.render(scene(), scale=float("nan")),
        lambda: xbsc.render(scene(), scale=float("inf")),
        lambda: xbsc.render(scene(), width=2**40),
        lambda: xbsc.render(broken_stroke()),
        lambda: xbsc.render(no_points()),
        lambda: xbsc.geometry(broken_stroke()),
        lambda: xbsc.geometry(empty, samples=2**70),
        lambda: xbsc.deform(empty, squash=0.5),
        lambda: xbsc.deform(scene(), squash=float("nan")),
        lambda: xbsc.deform(scene(), squash=0.5, lock=[("vase", 2**62, 1)]),
        lambda: xbsc.deform(scene(), squash=0.5, method="anneal", iterations=-1),
        lambda: xbsc.deform(scene(), squash=0.5, method="anneal", rate=float("nan")),
        lambda: xbsc.deform(scene(), squash=0.5, axis=float("inf")),
        lambda: xbsc.deform(scene(), squash=0.5, tolerance=0.0),
        lambda: xbsc.deform(scene(), strokes=42, squash=0.5),
        lambda: xbsc.diffuse(np.zeros((0, 0, 4), dtype=np.uint8)),
        lambda: xbsc.diffuse(np.zeros((1, 1, 4), dtype=np.uint8)),
        lambda: xbsc.diffuse(np.zeros((2, 2, 5)), np.ones((2, 2), dtype=bool)),
        lambda: xbsc.diffuse(np.zeros((100000, 0, 4), dtype=np.uint8)),
        lambda: xbsc.diffuse(np.full((2, 2, 4), 255, dtype=np.uint8), tolerance=float("nan")),
        lambda: xbsc.Stroke("s", np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2, 4)), degree=-1),
    ]


@pytest.mark.parametrize("call", _hostile_calls())
def test_hostile_input_raises_a_python_error_never_a_panic(call):
    # A Rust panic surfaces as pyo3_runtime.PanicException, a BaseException that the tuple
    # below does not catch: the test would fail with it.
    with pytest.raises((xbsc.XbscError, TypeError, ValueError, OverflowError, OSError)) as caught:
        call()
    assert type(caught.value).__name__ != "PanicException"


def test_diffusion_curve_errors_carry_the_cli_text(scratch):
    bad = scratch / "bad.xml"
    bad.write_text('<curves image_width="10" image_height="10" nb_curves="1">\n<curve/>\n</curves>')
    expected = cli_error("render", bad, "-o", scratch / "never.png")
    with pytest.raises(xbsc.RenderError) as caught:
        xbsc.render_diffusion_curves(bad)
    assert expected == f"xbsc render: {bad}: {caught.value}"
    with pytest.raises(FileNotFoundError):
        xbsc.render_diffusion_curves(scratch / "missing.xml")
    with pytest.raises(TypeError):
        xbsc.render_diffusion_curves(3)
    with pytest.raises(ValueError, match="give width or scale, not both"):
        xbsc.render_diffusion_curves(bad, width=3, scale=2.0)
