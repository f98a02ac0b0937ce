"""What the Python package's tests share: the built `xbsc` command-line program, the example
scenes, and a PNG reader for comparing renders with the CLI's files byte for byte."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
assert EXAMPLES, "no example scenes found"


def cli_path() -> Path:
    """The `xbsc` binary the Makefile built (XBSC_CLI), else target/release or target/debug."""
    given = os.environ.get("XBSC_CLI")
    candidates = [Path(given)] if given else [ROOT / "target/release/xbsc", ROOT / "target/debug/xbsc"]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise RuntimeError(
        f"the xbsc binary is not built (looked at {', '.join(map(str, candidates))}); run `make py-test`"
    )


def run_cli(*args, check=True):
    """Runs `xbsc ARGS`; returns the completed process (text output)."""
    done = subprocess.run([str(cli_path()), *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"xbsc {' '.join(map(str, args))} failed:\n{done.stderr}")
    return done


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)


def read_png(path) -> np.ndarray:
    """An 8-bit RGBA PNG (what `xbsc` writes) as an (H, W, 4) uint8 array, exactly its bytes."""
    with Image.open(path) as image:
        assert image.mode == "RGBA", f"{path}: {image.mode}, not 8-bit RGBA"
        return np.asarray(image).copy()


@pytest.fixture
def scratch(tmp_path):
    """A fresh folder for one test."""
    return tmp_path
