"""Shared fixtures. YADE is imported in-process from its Debian folder (see Makefile)."""
import pytest

from materials import params
from postproc import paths


@pytest.fixture(scope="session")
def material():
    return params.load_material()


@pytest.fixture(scope="session")
def checks_config():
    return params.read_toml(paths.CONTACT_CHECKS)
