"""The README's Python examples run as written: each ```python block of
README.md is executed, unchanged, in a fresh folder (what it writes stays
there) and its own namespace, so a renamed or moved public name fails
here."""
import re

import pytest

from conftest import ROOT


def python_blocks():
    text = (ROOT / "README.md").read_text()
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_the_readme_has_python_examples():
    assert len(python_blocks()) >= 2


@pytest.mark.parametrize("number", range(1, len(python_blocks()) + 1))
def test_readme_python_block_runs(number, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    source = python_blocks()[number - 1]
    exec(compile(source, f"README.md, python block {number}", "exec"),
         {"__name__": f"readme_block_{number}"})
