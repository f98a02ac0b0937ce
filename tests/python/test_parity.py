"""The package against the command-line program on every example: the same geometry, the same
pixels, the same deformations and solves."""

import json

import numpy as np
import pytest

import xbsc
from conftest import EXAMPLES, cli_json, read_png, run_cli

IDS = [p.name for p in EXAMPLES]


@pytest.mark.parametrize("path", EXAMPLES, ids=IDS)
@pytest.mark.parametrize("samples, tolerance", [(None, None), (5, 0.05)])
def test_geometry_is_the_cli_geometry(path, samples, tolerance):
    args = ["geometry", path]
    if samples is not None:
        args += ["--samples", samples, "--tolerance", tolerance]
    expected = cli_json(*args)["strokes"]
    got = xbsc.geometry(xbsc.Scene.load(path), samples=samples, tolerance=tolerance)
    assert len(got) == len(expected)
    for mine, theirs in zip(got, expected):
        assert mine["id"] == theirs["id"] and mine["degree"] == theirs["degree"]
        close = lambda a, b: np.testing.assert_allclose(a, np.asarray(b, dtype=float), rtol=0, atol=1e-12)
        close(mine["knots"], theirs["knots"])
        samples_list = theirs["samples"]
        close(mine["t"], [s["t"] for s in samples_list])
        for key in ("skeleton", "left", "right"):
            assert mine[key].shape == (len(samples_list), 2)
            close(mine[key], [s[key] for s in samples_list])
        close(mine["outline"], theirs["outline"])
        for kind in ("mesh", "region"):
            assert abs(mine["area"][kind] - theirs["area"][kind]) <= 1e-12 * max(1.0, theirs["area"][kind])


@pytest.mark.parametrize("path", EXAMPLES, ids=IDS)
def test_mesh_triangles_sum_to_the_mesh_area(path):
    for stroke in xbsc.geometry(xbsc.Scene.load(path)):
        t = stroke["mesh_triangles"]
        assert t.ndim == 3 and t.shape[1:] == (3, 2) and len(t) > 0
        u, v = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
        area = 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum()
        assert area == pytest.approx(stroke["area"]["mesh"], rel=1e-12)


RENDERS = [(p, mode, []) for p in EXAMPLES for mode in ("outline", "flat", "diffuse")] + [
    (EXAMPLES[0], "diffuse", ["--width", "173"]),
    (EXAMPLES[-1], "flat", ["--scale", "0.37"]),
]


@pytest.mark.parametrize(
    "path, mode, size", RENDERS, ids=[f"{p.stem}-{m}{''.join(s)}" for p, m, s in RENDERS]
)
def test_renders_are_the_cli_pngs_byte_for_byte(path, mode, size, scratch):
    out = scratch / "cli.png"
    run_cli("render", path, "-o", out, "--mode", mode, *size)
    options = {}
    if size:
        options[size[0][2:]] = int(size[1]) if size[0] == "--width" else float(size[1])
    image = xbsc.render(xbsc.Scene.load(path), mode=mode, **options)
    expected = read_png(out)
    assert image.dtype == np.uint8 and image.shape == expected.shape
    assert np.array_equal(image, expected), f"{(image != expected).any(axis=2).sum()} pixels differ"


def _deform_cases():
    vase = next(p for p in EXAMPLES if p.name == "vase.json")
    apple = next(p for p in EXAMPLES if p.name == "apple.json")
    return [
        (vase, ["--all", "--squash", "0.6"], dict(squash=0.6)),
        (vase, ["--all", "--stretch", "1.5", "--axis", "30", "--area", "mesh"], dict(stretch=1.5, axis=30, area="mesh")),
        (
            vase,
            ["--all", "--squash", "0.8", "--method", "anneal", "--iterations", "60", "--seed", "7", "--lock", "vase:0:1", "--fix", "vase:1"],
            dict(squash=0.8, method="anneal", iterations=60, seed=7, lock=[("vase", 0, 1)], fix=[("vase", 1)]),
        ),
        (apple, ["--stroke", "body-left", "--squash", "0.9", "--pivot", "300,300"], dict(strokes="body-left", squash=0.9, pivot=(300, 300))),
    ]


@pytest.mark.parametrize("path, args, options", _deform_cases(), ids=lambda v: None)
def test_deform_gives_the_cli_scene_and_stats(path, args, options, scratch):
    scene = xbsc.Scene.load(path)
    out = scratch / "deformed.json"
    lines = run_cli("deform", path, "-o", out, "--stats", *args).stdout.splitlines()
    expected = [json.loads(line) for line in lines]
    deformed, stats = xbsc.deform(scene, **options)
    assert deformed.to_json() == out.read_text()
    assert len(stats) == len(expected) > 0
    for mine, theirs in zip(stats, expected):
        assert mine.keys() == theirs.keys()
        assert isinstance(mine["ms"], float) and mine["ms"] >= 0
        for key in theirs:
            if key != "ms":
                assert mine[key] == theirs[key], key
    # The input scene is left as it was.
    assert scene.to_json() == xbsc.Scene.load(path).to_json()


def test_diffuse_solves_the_cli_problem(scratch):
    scene_path = next(p for p in EXAMPLES if p.name == "eye.json")
    constraints_png = scratch / "constraints.png"
    run_cli("render", scene_path, "-o", scratch / "render.png", "--width", "200", "--constraints", constraints_png)
    out = scratch / "solved.png"
    expected_stats = json.loads(run_cli("diffuse", constraints_png, "-o", out, "--stats").stdout)
    constraints = read_png(constraints_png)
    solution, stats = xbsc.diffuse(constraints)
    assert solution.dtype == np.float32 and solution.shape == constraints.shape[:2] + (3,)
    for key, value in expected_stats.items():
        if key != "ms":
            assert stats[key] == value, key
    # `xbsc diffuse` writes the solution of the free pixels to 8 bits and keeps the fixed ones.
    fixed = constraints[..., 3] == 255
    # (Rust's `round`: halves away from zero, unlike numpy's.)
    scaled = np.clip(solution, 0, 1) * np.float32(255)
    whole = np.trunc(scaled)
    free_rgb = (whole + (scaled - whole >= 0.5)).astype(np.uint8)
    written = read_png(out)
    assert np.array_equal(written[~fixed, :3], free_rgb[~fixed])
    assert np.array_equal(written[fixed], constraints[fixed])
    np.testing.assert_array_equal(solution[fixed], constraints[fixed][:, :3] / np.float32(255))


ORZAN = sorted((EXAMPLES[0].parent.parent / "crates/xbsc-render/tests/data/orzan").glob("*.xml"))


@pytest.mark.parametrize("path", ORZAN, ids=[p.name for p in ORZAN])
def test_diffusion_curve_files_render_as_the_cli_renders_them(path, scratch):
    out = scratch / "cli.png"
    run_cli("render", path, "-o", out, "--width", "180")
    expected = read_png(out)
    assert np.array_equal(xbsc.render_diffusion_curves(path, width=180), expected)
    assert np.array_equal(xbsc.render_diffusion_curves(path.read_text(), width=180), expected)


def test_there_are_diffusion_curve_files_to_compare():
    assert len(ORZAN) == 3
