"""The README cannot lie: its snippet runs and prints what the README shows."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parent.parent / "README.md"


def blocks(language: str) -> list[str]:
    """The fenced blocks of the README whose info string is ``language``."""
    found: list[str] = []
    current: list[str] | None = None
    info = ""
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            if current is None:
                current, info = [], line[3:].strip()
            else:
                if info == language:
                    found.append("\n".join(current) + "\n")
                current = None
        elif current is not None:
            current.append(line)
    return found


def test_snippet_prints_what_the_readme_shows():
    code = blocks("python")[0]
    shown = blocks("")[0]
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), np.printoptions(legacy=False):
        exec(compile(code, "README.md", "exec"), {})
    assert printed.getvalue().split() == shown.split()


def test_the_two_commands_are_marked_for_ci():
    text = README.read_text(encoding="utf-8")
    for tag in ("main-command", "test-command"):
        assert f"<!-- {tag} -->" in text and f"<!-- /{tag} -->" in text
    head = text.split("## ")[0]
    assert "wmm simulate straight" in head and "pytest" in head
