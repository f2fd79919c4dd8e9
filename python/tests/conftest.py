"""Shared paths and model loaders of the kane Python tests."""

import os

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
URDF = os.path.join(REPO, "tests", "data", "urdf")


def urdf_path(rel):
    """Absolute path of a vendored URDF (tests/data/urdf/<rel>)."""
    return os.path.join(URDF, rel)


@pytest.fixture(scope="session")
def panda():
    import kane

    return kane.load_urdf(
        urdf_path("panda/panda.urdf"), joint_dynamics="ignore", mimic="independent"
    )


@pytest.fixture(scope="session")
def anymal():
    import kane

    return kane.load_urdf(urdf_path("anymal_c/anymal.urdf"), base="floating")
