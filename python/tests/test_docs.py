"""The examples in the docstrings run and give what they show."""

import doctest

import pytest

import lumen
import lumen.centerline
import lumen.synth


@pytest.mark.parametrize("module", [lumen, lumen.centerline, lumen.synth], ids=lambda m: m.__name__)
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0, result
