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
