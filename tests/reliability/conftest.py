"""Fixtures of the fault-injection and bad-input campaign (``-m reliability``); the
helpers are in ``campaign.py``."""

from __future__ import annotations

from pathlib import Path

import pytest

from fishtail_twin.config import config_variant


@pytest.fixture(scope="session")
def standin(tmp_path_factory) -> Path:
    """The default config with the stand-in water (the faults do not depend on physics)."""
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})
