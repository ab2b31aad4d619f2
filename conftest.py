"""Root conftest: settings shared by the tests and the docstring examples."""

import numpy as np
import pytest
import pyvista as pv

pv.OFF_SCREEN = True


@pytest.fixture(autouse=True)
def _numpy_print_defaults():
    """Importing some libraries changes numpy's print options; examples assume the defaults."""
    np.set_printoptions(legacy=False)
    yield


@pytest.fixture(autouse=True)
def _doctest_numpy(doctest_namespace):
    doctest_namespace["np"] = np
