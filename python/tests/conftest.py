"""Shared fixtures: the repository, the roadvib command the package is compared with, a site
store for the whole session, and small grids of the examples (key edits) that keep the tests
within a few minutes on two cores."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"

#: Every example scenario of examples/ (the files .ci/run runs).
EXAMPLE_FILES = sorted(
    p.name
    for p in EXAMPLES.glob("*.toml")
    if p.name not in ("road_table_3_1.toml", "soil_homogeneous.toml", "soil_table_4_7.toml")
    and not p.name.startswith("random_road_")
    and p.name != "plateau_soil_uncertainty.toml"
)
# The statistical examples ([computation] method = "stochastic" | "monte-carlo"): the package
# runs the deterministic route only and refuses them (test_examples.py).
STATISTICAL_EXAMPLE_FILES = sorted(p.name for p in EXAMPLES.glob("random_road_*.toml"))
# The soil-ensemble example ([soil.uncertainty]): the package predicts one soil and refuses it.
SOIL_ENSEMBLE_EXAMPLE_FILES = ["plateau_soil_uncertainty.toml"]

#: A coarse grid for comparing the package with the command on every example: N = 64,
#: dt = 0.04 s (32 frequencies to 12.5 Hz) keeps the chapter 4 sites (soil model 2) to a few
#: seconds each; the comparison is of the same numbers on both sides, not of the physics.
SMALL_GRID = {"computation.n_samples": 64, "computation.dt_s": 0.04}


def roadvib_bin() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("ROADVIB_BIN", REPO / "target" / "release" / "roadvib"))
    if not path.exists():
        raise RuntimeError(f"{path} is missing: cargo build --release -p roadvib-cli (or set ROADVIB_BIN)")
    return path


def run_cli(*args: str, check: bool = True, cwd: pathlib.Path = REPO) -> subprocess.CompletedProcess:
    """Runs the roadvib command; returns the finished process (stdout, stderr as text)."""
    p = subprocess.run(
        [str(roadvib_bin()), *args], cwd=cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    if check and p.returncode != 0:
        raise AssertionError(f"roadvib {' '.join(args)} failed: {p.stderr}")
    return p


def cli_error(*args: str, cwd: pathlib.Path = REPO) -> str:
    """The message the command prints for a failing call (``error: MESSAGE``)."""
    p = run_cli(*args, check=False, cwd=cwd)
    assert p.returncode != 0, f"roadvib {' '.join(args)} should fail"
    lines = [line for line in p.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("error: ") :]


def read_csv(path: pathlib.Path) -> tuple[list[str], np.ndarray]:
    """A CSV of the command: its header and its values (after the # lines)."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    values = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return header, values


def as_printed(values: np.ndarray) -> np.ndarray:
    """``values`` rounded as the command's CSV files print them (10 significant digits)."""
    return np.vectorize(lambda v: float(f"{v:.9e}"))(np.asarray(values, dtype=np.float64))


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory) -> pathlib.Path:
    """One site store for the session, shared by the package and the command."""
    return tmp_path_factory.mktemp("site-store")


@pytest.fixture(scope="session")
def plateau_run(cache_dir, tmp_path_factory):
    """``roadvib run`` on examples/plateau_volvo_fe7.toml (full grid): the folder and its
    summary.json."""
    out = tmp_path_factory.mktemp("plateau-run")
    run_cli("run", "examples/plateau_volvo_fe7.toml", "--out", str(out), "--cache-dir", str(cache_dir), "--quiet")
    return out, json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="session")
def small_plateau_file(tmp_path_factory) -> pathlib.Path:
    """The §3.5.2 example on N = 256, dt = 0.02 s with a fixed image distance (one site for
    every speed), written as a file."""
    import roadvib

    s = roadvib.Scenario.from_file(EXAMPLES / "plateau_volvo_fe7.toml").with_(
        {"computation.n_samples": 256, "computation.dt_s": 0.02, "computation.image_distance_m": 300.0}
    )
    path = tmp_path_factory.mktemp("small") / "plateau_small.toml"
    path.write_text(s.to_toml())
    return path


def python_cmd(
    code: str, env: dict | None = None, cwd: pathlib.Path = REPO, new_session: bool = False
) -> subprocess.CompletedProcess:
    """Runs ``python -c code`` with this interpreter (in a session of its own if asked)."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(
        [sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, env=full_env,
        stdin=subprocess.DEVNULL, start_new_session=new_session,
    )
