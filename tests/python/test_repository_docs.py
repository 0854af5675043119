"""Issue items on the repository itself: no file refers to a path outside the repository (the
model is documented in docs/, in the repository's own words), and the docs read as a user's
manual, not as a development log."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# Paths beside a checkout that a user of the repository does not have.
OUTSIDE = re.compile(r"\.\./shared|shared/spec/|shared/seed/|shared/fuzz/|/work/")

# Phrases of a development log: history of the code instead of what it does.
LOG_PHRASES = re.compile(r"first attempt|previous session|earlier definition|last session|"
                         r"before this change|in this session|we found|I found|I measured",
                         re.IGNORECASE)


def tracked(*patterns: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files", *patterns], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.split()
    return [ROOT / p for p in out]


def text_files() -> list[Path]:
    return [p for p in tracked() if p.suffix in {".md", ".rs", ".py", ".toml", ".sh", ".c",
                                                  ".h", ".txt", ".xml", ".html", ".yml"}
            and p.is_file()]


def test_no_file_refers_to_a_path_outside_the_repository():
    hits = [f"{p.relative_to(ROOT)}:{n}: {line.strip()}"
            for p in text_files() if p.name != Path(__file__).name
            for n, line in enumerate(p.read_text(errors="replace").splitlines(), 1)
            if OUTSIDE.search(line)]
    assert not hits, "\n".join(hits)


def test_docs_read_as_a_manual():
    docs = tracked("docs/*.md", "README.md")
    assert len(docs) >= 8
    hits = [f"{p.relative_to(ROOT)}:{n}: {line.strip()}"
            for p in docs
            for n, line in enumerate(p.read_text().splitlines(), 1)
            if LOG_PHRASES.search(line)]
    assert not hits, "\n".join(hits)


def test_the_checks_find_what_they_look_for():
    """The patterns are not vacuous."""
    assert OUTSIDE.search("see ../shared/spec/model.md")
    assert LOG_PHRASES.search("A first attempt used L = 20 m")
