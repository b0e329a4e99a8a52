"""The example of docs/python.md (the README's "Python" section links it) runs."""

import os
import re

from conftest import REPO


def test_the_docs_example_runs(capsys):
    text = (REPO / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has a ```python block"
    cwd = os.getcwd()
    os.chdir(REPO)  # the example names cases/ relative to the repository
    try:
        for code in blocks:
            exec(compile(code, "docs/python.md", "exec"), {"__name__": "__docs__"})
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "model.elements" in out and "ok" in out
