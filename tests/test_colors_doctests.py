"""Every public colour function documents its parameters, result and a runnable example
(the examples themselves run through pytest --doctest-modules)."""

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
