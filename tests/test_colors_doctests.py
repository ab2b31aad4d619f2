"""The runnable examples in the colour docstrings."""

import doctest
import importlib

import pytest

MODULES = ["conversions", "interpolation", "spectrum", "hexcone", "plots"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(f"shadekit.colors.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert result.failed == 0
    assert result.attempted > 0


def test_every_public_function_has_an_example():
    import shadekit.colors as colors
    from shadekit.colors import plots

    for module, names in ((colors, colors.__all__), (plots, plots.__all__)):
        for name in names:
            obj = getattr(module, name)
            if callable(obj):
                doc = obj.__doc__ or ""
                assert "Examples" in doc and ">>>" in doc, name
                assert "Parameters" in doc and "Returns" in doc, name
