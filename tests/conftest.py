import importlib.util
from pathlib import Path

import numpy as np
import pytest

from swarm_abm import ENGINES, Params, SwarmModel


@pytest.fixture(autouse=True)
def strict_numerics():
    """Fail on any floating-point error of numpy instead of carrying a NaN along.

    It does not reach numba-compiled code (an ``@njit`` function returns inf and NaN under it
    silently): tests/test_properties.py checks the fast engine's state for NaN and inf instead.
    """
    with np.errstate(all="raise"):
        yield


@pytest.fixture(params=ENGINES)
def engine(request):
    """Each spec test that takes this runs on both engines (test ids ``mesa`` and ``fast``)."""
    return request.param


ROOT = Path(__file__).resolve().parents[1]


def script(path, name):
    """A script of the repository (``batch/law.py``, ...) imported from its file as ``name``.

    A fresh module each call, not put in ``sys.modules``: the scripts are not a package.
    """
    spec = importlib.util.spec_from_file_location(name, ROOT / path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def hand_built(positions, k, engine, L=20.0, **changes):
    """A model whose trackers sit where the test puts them, the target far away."""
    positions = np.asarray(positions, dtype=float)
    model = SwarmModel(N=len(positions), k=k, L=L, seed=0, engine=engine, **changes)
    model.swarm.x[:] = positions
    model.target_state.position[:] = (-L / 2, -L / 2)
    model.target_state.waypoint[:] = (-L / 2, -L / 2 + 0.1)
    return model


@pytest.fixture
def params():
    return Params(N=20, L=12.0, k=5)
