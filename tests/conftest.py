"""Shared fixtures. Caches (matplotlib, jupyter, hypothesis) stay out of the
user's home: in a temporary directory of the session, removed at exit."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path

import pytest

_CACHE = Path(tempfile.mkdtemp(prefix="fiberdt-test-cache-"))
atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)
for var, sub in (
    ("MPLCONFIGDIR", "matplotlib"),
    ("XDG_CACHE_HOME", "xdg-cache"),
    ("JUPYTER_CONFIG_DIR", "jupyter-config"),
    ("JUPYTER_DATA_DIR", "jupyter-data"),
    ("IPYTHONDIR", "ipython"),
):
    os.environ.setdefault(var, str(_CACHE / sub))
os.environ.setdefault("PIP_CACHE_DIR", str(_CACHE / "pip"))

import hypothesis_profiles  # noqa: E402, F401  (registers the `default` and `fast` profiles)

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def maps():
    from fiberdt.physics.schemes import SCHEMES
    from fiberdt.symbolic.derivation import derived_maps

    return {name: derived_maps(name) for name in SCHEMES}


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """The smoke study, built once per test session in a scratch copy.
    Read-only: a test that changes anything takes :func:`smoke_copy`."""
    from workflow_helpers import SMOKE, copy_repository, snakemake

    workdir = copy_repository(tmp_path_factory.mktemp("smoke"))
    snakemake(workdir, *SMOKE)
    return workdir


@pytest.fixture
def smoke_copy(smoke_run, tmp_path):
    """A private copy of the built smoke study (results and Snakemake's
    records included, times kept), for a test that changes it."""
    destination = tmp_path / "smoke"
    shutil.copytree(smoke_run, destination, symlinks=True)
    return destination


def pytest_addoption(parser):
    parser.addoption("--reverse", action="store_true", help="run the tests in reverse order (order must not matter)")


#: Fixtures that copy the repository for Snakemake: a test taking one starts
#: Snakemake (dry runs, seconds each) and is a ``workflow`` test.
WORKFLOW_FIXTURES = {"bare", "bare_for_property", "smoke_run", "smoke_copy"}


def pytest_collection_modifyitems(config, items):
    if config.getoption("--reverse"):
        items.reverse()
    for item in items:
        if WORKFLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.workflow)
    # LIGGGHTS tests skip with a reason where it is missing; `make test`
    # installs it and sets FIBERDT_REQUIRE_LIGGGHTS=1, so CI never skips them.
    if shutil.which("liggghts") is None:
        if os.environ.get("FIBERDT_REQUIRE_LIGGGHTS") == "1":
            raise pytest.UsageError("FIBERDT_REQUIRE_LIGGGHTS=1 but the liggghts program is not on PATH (run `make setup`)")
        skip = pytest.mark.skip(reason="needs Debian's liggghts package (`make setup` installs it)")
        for item in items:
            if "liggghts" in item.keywords:
                item.add_marker(skip)
