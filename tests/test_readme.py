"""The Python examples of the README and of the docs pages run as written (docs that match
behaviour). A ```` ```python ```` block is a complete example; a fragment that needs names from
its page is fenced ```` ```py ```` and is not run."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]
BLOCKS = [
    (page, code)
    for page in PAGES
    for code in re.findall(r"```python\n(.*?)```", page.read_text(encoding="utf-8"), flags=re.S)
]


def _id(page: Path, k: int) -> str:
    return f"{page.relative_to(ROOT)}:block{k}"


IDS = [_id(page, [p for p, _ in BLOCKS[:i]].count(page)) for i, (page, _) in enumerate(BLOCKS)]


def test_readme_has_python_examples():
    assert sum(page == README for page, _ in BLOCKS) >= 2
    # and the pages that hold one each (the MJCF, the execution plan, the hold test, compliance)
    assert {"simulation.md", "execution-plan.md", "hold-test.md", "compliance.md"} <= {p.name for p, _ in BLOCKS}


@pytest.mark.parametrize("page, code", BLOCKS, ids=IDS)
def test_readme_example_runs(page, code, capsys):
    exec(compile(code, str(page), "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out.strip()  # every example prints what it shows
