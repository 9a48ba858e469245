"""Shared fixtures. YADE is imported in-process from its Debian folder (see Makefile).

Markers (pytest.ini): `yade` for a test that runs YADE, in this process or another. `make test-fast`
(TEST_FAST=1, -m "not yade") runs the rest with YADE out of reach: importing it fails and a `yade`
command exits at once, so that a test that needs YADE and is not marked fails loudly there; a
module marked as a whole (pytestmark = [pytest.mark.yade, ...]) is not even collected.
"""
import os
import stat
import sys
import tempfile
from pathlib import Path

import pytest

from materials import params
from postproc.base import paths

FAST = os.environ.get("TEST_FAST") == "1"
WHOLE_MODULE_MARK = "pytestmark = [pytest.mark.yade"  # the start of a module's marks, alone or in a list

if FAST:
    for module in ("yade", "minieigen", "minieigenHP"):
        sys.modules[module] = None  # import yade raises ImportError
    _stub = Path(tempfile.mkdtemp(prefix="no_yade_")) / "yade"
    _stub.write_text("#!/bin/sh\necho 'make test-fast: this test runs yade: mark it pytest.mark.yade' >&2\nexit 97\n")
    _stub.chmod(_stub.stat().st_mode | stat.S_IEXEC)
    os.environ["PATH"] = f"{_stub.parent}{os.pathsep}{os.environ['PATH']}"


def pytest_ignore_collect(collection_path, config):
    """In the fast lane, leave out the modules marked yade as a whole (they import YADE's side)."""
    if FAST and collection_path.suffix == ".py" and collection_path.name.startswith("test_"):
        return WHOLE_MODULE_MARK in collection_path.read_text(encoding="utf-8")
    return None


@pytest.fixture(scope="session")
def material():
    return params.load_material()


@pytest.fixture(scope="session")
def checks_config():
    return params.read_toml(paths.CONTACT_CHECKS)
