"""The Python example in README.md runs as written, so the documentation cannot drift."""

import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[3] / "README.md"


def test_readme_python_example_runs(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README.md has no ```python block"
    namespace = {}
    exec(compile(blocks[0], str(README), "exec"), namespace)
    arc = namespace["arc"]
    # The example's quarter circle: every point lies on the unit circle.
    import numpy as np

    pts = arc.evaluate(np.linspace(0.0, 1.0, 101))
    assert np.max(np.abs(np.hypot(pts[:, 0], pts[:, 1]) - 1.0)) <= 1e-15
    # The example's invalid curve raises and prints the C message.
    assert "not non-decreasing at index 2" in capsys.readouterr().out


PACKAGE_README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def test_package_readme_python_examples_run():
    """Every ```python block of bindings/python/README.md runs, in order, in one namespace."""
    blocks = re.findall(r"```python\n(.*?)```", PACKAGE_README.read_text(), flags=re.S)
    assert len(blocks) >= 3
    namespace = {}
    for block in blocks:
        exec(compile(block, str(PACKAGE_README), "exec"), namespace)
    assert namespace["removed"] == 0  # 0.5 is needed by the example curve
    assert namespace["left"].domain == (0.0, 0.4) and namespace["right"].domain == (0.4, 1.0)
