"""The static book (make book): what it shows, what it must never show, and that it holds together.

The book is built once per session (tests/book_build.py); these tests read the built files.
The browser checks (maths typeset, images load, the toggle, search) are in tests/test_browser.py.
"""

from __future__ import annotations

import html
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import nbformat
import pytest

from book_build import REPO, book_script, build_book, rebuild_book
from conftest import chapters

book = book_script()  # book/build.py

CHAPTERS = chapters()


@pytest.fixture(scope="module")
def site():
    return build_book()["html"]


class Page(HTMLParser):
    """Links, ids, scripts and the visible text of one HTML file."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.links, self.ids, self.scripts, self.styles = [], set(), [], []
        self.text = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("href") is not None:
            self.links.append(a["href"])
        if tag in ("img", "script", "source") and a.get("src"):
            self.links.append(a["src"])
            if tag == "script":
                self.scripts.append(a["src"])
        if tag == "link" and a.get("href"):
            self.links.append(a["href"])
            if "stylesheet" in (a.get("rel") or ""):
                self.styles.append(a["href"])

    def handle_data(self, data):
        self.text.append(data)


def parse(path: Path) -> Page:
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def pages(site: Path) -> list[Path]:
    return sorted(site.rglob("*.html"))


def site_text(site: Path) -> str:
    """Everything a visitor could read or download: page text, raw HTML, the search index."""
    chunks = []
    for path in site.rglob("*"):
        if path.is_file() and path.suffix in (".html", ".js", ".txt", ".ipynb", ".md", ".json", ".inv") \
                and "_static" not in path.parts:
            raw = path.read_text(encoding="utf-8", errors="replace")
            chunks.append(raw)
            if path.suffix == ".html":
                chunks.append(html.unescape(re.sub(r"<[^>]+>", "", raw)))
    return "\n".join(chunks)


def normalise(line: str) -> str:
    return " ".join(line.split())


def leaks(lines: list[str], text: str) -> list[str]:
    """The lines found in `text`: as a line of it, or (long enough to be specific) inside one."""
    site_lines = {normalise(l) for l in text.splitlines()}
    flat = normalise(text)
    return [l for l in lines if l in site_lines or (len(l) >= 30 and l in flat)]


class Visible:
    """What the book may show: the chapters as the reader gets them. checks.py repeats some
    scene-drawing lines of the notebooks, with other comments and line breaks: a line counts as
    shown if it occurs, spaces and trailing comments aside, in the visible code."""

    def __init__(self):
        code = []
        for ch in CHAPTERS:
            for cell in book.reader_notebook(ch).cells:
                code += [re.sub(r"\s+#[^'\"]*$", "", line) for line in cell.source.splitlines()]
        self.flat = re.sub(r"\s+", "", "".join(code))

    def __contains__(self, line: str) -> bool:
        return re.sub(r"\s+", "", re.sub(r"\s+#[^'\"]*$", "", line)) in self.flat


_visible: list = []


def visible_lines() -> Visible:
    if not _visible:
        _visible.append(Visible())
    return _visible[0]


def secret_lines(text: str) -> list[str]:
    # Lines of a few characters ("else:", "return A", ")") say nothing and occur everywhere.
    return [normalise(l) for l in text.splitlines() if len(normalise(l).replace(" ", "")) >= 10]


def hidden_test_text(chapter: str) -> str:
    nb = nbformat.read(REPO / "solutions" / chapter / f"{chapter}.ipynb", as_version=4)
    out = []
    for cell in nb.cells:
        inside = False
        for line in cell.source.splitlines():
            if line.strip().startswith(book.BEGIN_HIDDEN):
                inside = True
            elif line.strip().startswith(book.END_HIDDEN):
                inside = False
            elif inside:
                out.append(line)
    return "\n".join(out)


def test_one_page_per_chapter_and_the_landing_and_references_pages(site):
    for ch in CHAPTERS:
        assert (site / "chapters" / f"{ch}.html").is_file(), f"no page for chapter {ch}"
    assert (site / "index.html").is_file() and (site / "references.html").is_file()
    assert (site / "search.html").is_file() and (site / "searchindex.js").is_file()
    index = parse(site / "index.html")
    for ch in CHAPTERS:
        assert f"chapters/{ch}.html" in index.links, f"the landing page has no card for {ch}"
    covers = [l for l in index.links if "_images/" in l]
    assert len(covers) >= len(CHAPTERS) - 1, f"one figure per chapter on the landing page, got {covers}"


@pytest.mark.parametrize("chapter", [c for c in CHAPTERS
                                     if "BEGIN HIDDEN" in (REPO / "solutions" / c / f"{c}.ipynb").read_text()])
def test_no_hidden_test_line_in_the_built_site(site, chapter):
    text = site_text(site)
    shown = visible_lines()
    hidden = [l for l in secret_lines(hidden_test_text(chapter)) if l not in shown]
    assert hidden, "the scan found no hidden-test line to look for"
    leaked = leaks(hidden, text)
    assert not leaked, f"hidden tests of {chapter} appear in the book: {leaked[:5]}"
    assert "BEGIN HIDDEN TESTS" not in text and "BEGIN SOLUTION" not in text


@pytest.mark.parametrize("chapter", [c for c in CHAPTERS if (REPO / "solutions" / c / "checks.py").is_file()])
def test_no_line_of_checks_py_in_the_built_site(site, chapter):
    text = site_text(site)
    shown = visible_lines()
    lines = [l for l in secret_lines((REPO / "solutions" / chapter / "checks.py").read_text()) if l not in shown]
    assert len(lines) > 10
    leaked = leaks(lines, text)
    assert not leaked, f"lines of {chapter}/checks.py appear in the book: {leaked[:5]}"


def test_exercises_show_task_test_and_a_folded_solution(site):
    for ch in CHAPTERS:
        nb = nbformat.read(REPO / "solutions" / ch / f"{ch}.ipynb", as_version=4)
        n_solutions = sum(1 for c in nb.cells if c.cell_type == "code" and book.nbgrader(c).get("solution"))
        raw = (site / "chapters" / f"{ch}.html").read_text(encoding="utf-8")
        assert raw.count("Your task (as in the student notebook)") == n_solutions, ch
        # MyST-NB folds a hide-input cell into <details> whose summary is our prompt
        folded = re.findall(r"<details class=\"[^\"]*hide[^\"]*above-input\">\s*<summary[^>]*>"
                            r"\s*<p class=\"collapsed[^\"]*\">Show solution</p>", raw)
        assert len(folded) == n_solutions, f"{ch}: {len(folded)} folded solutions for {n_solutions} exercises"
        assert raw.count("# YOUR CODE HERE") >= n_solutions, f"{ch}: the student's stub is missing"
        text = normalise(html.unescape(re.sub(r"<[^>]+>", "", raw)))
        for cell in nb.cells:  # every line of every visible test is on the page
            meta = book.nbgrader(cell)
            if cell.cell_type == "code" and meta.get("grade") and not meta.get("solution"):
                for line in secret_lines(book.strip_between(cell.source, book.BEGIN_HIDDEN, book.END_HIDDEN)):
                    assert line in text, f"{ch}: visible test line missing from the page: {line}"


def test_written_answers_fold_behind_a_control(site):
    """A written task's model answer and rubric (a hand-graded answer cell) are on the page, folded."""
    for ch in CHAPTERS:
        nb = nbformat.read(REPO / "solutions" / ch / f"{ch}.ipynb", as_version=4)
        n_written = sum(1 for c in nb.cells if c.cell_type == "markdown" and book.nbgrader(c).get("solution"))
        raw = (site / "chapters" / f"{ch}.html").read_text(encoding="utf-8")
        # sphinx-design's dropdowns (the code solutions fold through MyST-NB's hide-input instead)
        folded = re.findall(r"<details class=\"[^\"]*sd-dropdown[^\"]*\"[^>]*>\s*<summary[^>]*>\s*(?:<[^>]+>\s*)*"
                            r"Show (?:the model answer|solution)", raw)
        assert len(folded) == n_written, f"{ch}: {len(folded)} folded answers for {n_written} written tasks"


def test_every_internal_link_resolves_and_nothing_loads_from_the_web(site):
    url = book.repo_url()
    broken, remote_assets, repo_links = [], [], set()
    cache: dict[Path, Page] = {}
    for path in pages(site):
        if "_static" in path.relative_to(site).parts:
            continue  # the theme's template fragments, not pages
        page = cache[path] = cache.get(path) or parse(path)
        for link in page.links:
            parts = urlsplit(link)
            if parts.scheme in ("http", "https") or link.startswith("//"):
                if link.startswith(url + "/"):
                    repo_links.add(link)
                continue
            if parts.scheme in ("mailto", "javascript", "data"):
                continue
            target = (path.parent / unquote(parts.path)).resolve() if parts.path else path
            if not target.exists():
                broken.append(f"{path.relative_to(site)} -> {link}")
                continue
            if parts.fragment and target.suffix == ".html":
                if target not in cache:
                    cache[target] = parse(target)
                ids = cache[target].ids
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{path.relative_to(site)} -> {link} (no such anchor)")
        remote_assets += [s for s in page.scripts + page.styles
                          if urlsplit(s).scheme in ("http", "https") or s.startswith("//")]
    assert not broken, f"{len(broken)} broken links, e.g. {broken[:10]}"
    assert not remote_assets, f"pages load scripts or styles from the web: {sorted(set(remote_assets))}"
    # links to the repository name files that exist in it
    for link in repo_links:
        m = re.match(re.escape(url) + r"/(?:blob|tree)/[^/]+/(.+)", link)
        if m:
            assert (REPO / unquote(m.group(1))).exists(), f"the repository has no {m.group(1)} ({link})"


def test_every_chapter_page_links_to_its_student_notebook_and_its_source(site):
    url, branch = book.repo_url(), book.repo_branch()
    for ch in CHAPTERS:
        links = parse(site / "chapters" / f"{ch}.html").links
        assert f"{url}/blob/{branch}/notebooks/{ch}/{ch}.ipynb" in links, f"{ch}: no link to the student notebook"
        assert f"{url}/blob/{branch}/solutions/{ch}/{ch}.ipynb" in links, f"{ch}: no link to the source"


def test_mathjax_is_bundled_and_configured_for_offline_use(site):
    assert (site / "_static" / "mathjax" / "tex-chtml-full.js").is_file()
    assert list((site / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    for ch in CHAPTERS:
        page = parse(site / "chapters" / f"{ch}.html")
        assert any(s.startswith("../_static/mathjax/tex-chtml-full.js") for s in page.scripts), ch


def test_references_page_has_the_sources_and_each_chapters_references(site):
    text = html.unescape(re.sub(r"<[^>]+>", "", (site / "references.html").read_text(encoding="utf-8")))
    text = text.replace("\u2019", "'")  # smart quotes
    for name in ("Forsyth", "Crowley", "Lien", "MSR-TR-98-71"):
        assert name in text
    for ch in CHAPTERS:
        nb = nbformat.read(REPO / "solutions" / ch / f"{ch}.ipynb", as_version=4)
        title, _ = book.title_and_blurb(nb)
        if book.references_section(nb):
            assert title.split("—")[-1].split(":")[-1].strip()[:20] in text, f"{ch}'s references are missing"


def test_the_build_leaves_the_notebooks_without_outputs():
    for ch in CHAPTERS:
        nb = nbformat.read(REPO / "solutions" / ch / f"{ch}.ipynb", as_version=4)
        assert not any(c.get("outputs") for c in nb.cells if c.cell_type == "code"), ch


def test_an_unchanged_rebuild_comes_from_the_cache_in_under_30_s(site):
    seconds, log = rebuild_book()
    assert log.count("from the execution cache") == len(CHAPTERS), log
    assert seconds < 30, f"an unchanged rebuild took {seconds:.0f} s"


def test_a_cell_error_fails_the_build(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1"),
                                         nbformat.v4.new_code_cell("raise RuntimeError('broken figure')")])
    with pytest.raises(SystemExit, match="failed to execute: 99_broken"):
        book.execute_all({"99_broken": nb}, tmp_path, jobs=1, timeout=60)
    assert not list(tmp_path.glob("99_broken-*.ipynb")), "a failed run must not enter the cache"


def test_a_prose_edit_reuses_the_cached_run_and_a_code_edit_does_not():
    nb = book.reader_notebook(CHAPTERS[0])
    key = book.cache_key(nb)
    prose = next(c for c in nb.cells if c.cell_type == "markdown")
    prose.source += "\n\nOne more sentence."
    assert book.cache_key(nb) == key
    code = next(c for c in nb.cells if c.cell_type == "code")
    code.source += "\nx_book_test = 1"
    assert book.cache_key(nb) != key
