"""No notebook or page of the course points at a folder outside the repository.

The course was written from source texts kept next to the repository during development
(``shared/sources/000_*.txt`` and so on). A reader of the course has no such folder: every chapter
cites its sources bibliographically (authors, title, chapter, year, a public link where one exists).
This test fails when a solution notebook, a released notebook or a page of the book (``book/``, when
the repository has one) names a path outside the repository: ``shared/``, a parent directory
``../``, one of the development file names ``000_*``, ``001_*``, ``002_*``, or their numbers
("source 000").
"""
import json
import pathlib
import re

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent

# Each pattern with the reason a reader cannot follow it.
OUTSIDE = [
    (re.compile(r"(?<![\w.-])shared/"), "a folder 'shared/' next to the repository"),
    (re.compile(r"(?<![\w.])\.\./"), "a path into the parent directory '../'"),
    (re.compile(r"(?<![\w.-])00[0-2]_(?:[0-9a-f]{4,}|\*|\b)"), "a development source file name (000_*, 001_*, 002_*)"),
    (re.compile(r"\bsources? 00[0-2]\b", re.I), "a development source number ('source 000')"),
]
BOOK_SUFFIXES = {".md", ".ipynb", ".rst", ".txt", ".html", ".yml", ".yaml", ".toml", ".py", ".cfg"}


def _notebooks():
    return sorted([*REPO.glob("solutions/[0-9][0-9]_*/*.ipynb"), *REPO.glob("notebooks/[0-9][0-9]_*/*.ipynb")])


def _book_pages():
    book = REPO / "book"
    if not book.is_dir():
        return []
    skip = {"_build", ".ipynb_checkpoints", "__pycache__"}
    return sorted(p for p in book.rglob("*") if p.is_file() and p.suffix in BOOK_SUFFIXES
                  and not skip.intersection(p.relative_to(book).parts))


def _texts(path):
    """(where, text) pieces of a file: every cell of a notebook (source and text outputs), else the file."""
    if path.suffix != ".ipynb":
        yield "", path.read_text(encoding="utf-8", errors="replace")
        return
    nb = json.loads(path.read_text(encoding="utf-8"))
    for i, cell in enumerate(nb.get("cells", [])):
        src = cell.get("source", "")
        yield "cell %d" % i, "".join(src) if isinstance(src, list) else src
        for out in cell.get("outputs", []) or []:
            text = out.get("text") or (out.get("data") or {}).get("text/plain") or ""
            yield "cell %d output" % i, "".join(text) if isinstance(text, list) else text


def problems_in(path):
    found = []
    for where, text in _texts(path):
        for lineno, line in enumerate(text.splitlines(), 1):
            for pattern, why in OUTSIDE:
                m = pattern.search(line)
                if m:
                    found.append("%s %s line %d: %s (%r)" % (path.relative_to(REPO), where, lineno, why,
                                                           line.strip()[max(0, m.start() - 40): m.end() + 40]))
    return found


FILES = _notebooks() + _book_pages()


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(REPO)) for p in FILES])
def test_no_reference_outside_the_repository(path):
    found = problems_in(path)
    assert not found, "cite the work bibliographically instead:\n" + "\n".join(found)


def test_the_patterns_catch_what_they_must(tmp_path):
    """The test itself can fail: each pattern catches its kind of reference and spares ordinary text."""
    bad = ["see `shared/sources/README.md`", "file `000_*` of the sources", "(`001_ab95d55f4693f141.txt`)",
           "open ../shared/data/zhang/", "Lien's slides (`002_*.txt`)",
           "section 6.3.2 (source 000)", "(course source 002)"]
    good = ["Forsyth and Ponce, *Computer Vision: A Modern Approach*, ch. 6", "x = 1000_000",
            "a shared convention", "np.r_[0.0, 1.0]", "range 0..1", "the file camgeo/data.py"]
    page = tmp_path / "page.md"
    for text in bad:
        page.write_text(text)
        assert any(p.search(text) for p, _ in OUTSIDE), text
    for text in good:
        assert not any(p.search(text) for p, _ in OUTSIDE), text
