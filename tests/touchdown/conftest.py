"""Shared fixtures of the touchdown tests: lander specs and their built plants (module scope)."""

from __future__ import annotations

from pathlib import Path

import pytest

from landsafe.lander import load_lander_spec

LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"


@pytest.fixture(scope="session")
def lem4c():
    return load_lander_spec(LANDERS / "lem4c.yaml")


@pytest.fixture(scope="session", params=["lem4c.yaml", "lem3c.yaml", "lem4it.yaml", "rll.yaml"])
def any_lander(request):
    return load_lander_spec(LANDERS / request.param)
