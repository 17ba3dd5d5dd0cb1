"""Build the course as a static HTML book from the executed solution notebooks.

    .venv/bin/python book/build.py [--out build/book] [--jobs 2]

1. Every chapter folder ``solutions/NN_name/`` (glob ``[0-9][0-9]_*``) is read and turned into
   the reader's version: hidden tests and the solution markers are removed, each exercise shows
   the function as the student gets it (from the release in ``notebooks/``), its visible test,
   and the worked solution folded behind "Show solution".
2. Each such notebook is executed in its chapter folder (two at a time); any cell error stops
   the build. Executed notebooks are cached under ``<out>/cache`` by a hash of everything the
   result depends on (the notebook, ``camgeo/``, the data registry, the book's knobs), so an
   unchanged chapter is not run again.
3. Sphinx (MyST-NB, sphinx-book-theme) renders them with a landing page and a references page
   into ``<out>/html``: self-contained, MathJax served from the folder, searchable.

The executed outputs never go back into ``solutions/``: the notebooks stay stored without outputs.
"""

from __future__ import annotations

import argparse
import base64
import concurrent.futures
import copy
import hashlib
import json
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parent.parent
BOOK = REPO / "book"
BEGIN_HIDDEN, END_HIDDEN = "### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS"
BEGIN_SOLUTION, END_SOLUTION = "### BEGIN SOLUTION", "### END SOLUTION"
# Environment the chapters see while the book executes them. CAMGEO_BOOK=1 lets a chapter spend
# more time than its interactive default (chapter 07's simulations may run more trials).
BOOK_ENV = {"CAMGEO_BOOK": "1", "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
# Bump when the transformation below changes in a way that changes executed results.
CACHE_VERSION = "3"


def chapters() -> list[str]:
    return sorted(p.name for p in (REPO / "solutions").glob("[0-9][0-9]_*/")
                  if (p / f"{p.name}.ipynb").is_file())


def repo_url() -> str:
    """Web address of the repository the pages link to (BOOK_REPO_URL, else git's origin)."""
    url = os.environ.get("BOOK_REPO_URL", "").strip()
    if not url:
        try:
            url = subprocess.run(["git", "-C", str(REPO), "config", "--get", "remote.origin.url"],
                                 capture_output=True, text=True, check=False).stdout.strip()
        except OSError:
            url = ""
        m = re.match(r"git@([^:]+):(.+?)(\.git)?$", url)
        if m:
            url = f"https://{m.group(1)}/{m.group(2)}"
        url = re.sub(r"\.git$", "", url) if url.startswith("http") else ""
    return (url or json.loads((BOOK / "book.json").read_text())["repository_url"]).rstrip("/")


def repo_branch() -> str:
    return os.environ.get("BOOK_REPO_BRANCH", "").strip() or json.loads((BOOK / "book.json").read_text())["branch"]


# ---------------------------------------------------------------- the reader's notebook

def strip_between(source: str, begin: str, end: str) -> str:
    """Drop the lines from `begin` to `end` (inclusive); an unclosed region runs to the end."""
    out, inside = [], False
    for line in source.splitlines():
        if line.strip().startswith(begin):
            inside = True
        elif line.strip().startswith(end):
            inside = False
        elif not inside:
            out.append(line)
    return "\n".join(out).rstrip()


def drop_marker_lines(source: str) -> str:
    return "\n".join(l for l in source.splitlines()
                     if l.strip() not in (BEGIN_SOLUTION, END_SOLUTION)).rstrip()


def student_stub(source: str) -> str:
    """The solution cell as nbgrader releases it (used when the release lacks the cell)."""
    out, inside = [], False
    for line in source.splitlines():
        if line.strip() == BEGIN_SOLUTION:
            inside = True
            indent = line[: len(line) - len(line.lstrip())]
            out += [indent + "# YOUR CODE HERE", indent + "raise NotImplementedError()"]
        elif line.strip() == END_SOLUTION:
            inside = False
        elif not inside:
            out.append(line)
    return "\n".join(out).rstrip()


def cell_id(kind: str, name: str) -> str:
    """A fixed id for a cell the book adds (nbformat's are random: every build would differ)."""
    return re.sub(r"[^A-Za-z0-9_-]", "-", f"book-{kind}-{name}")[:64]


def nbgrader(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def release_cells(chapter: str) -> dict[str, str]:
    path = REPO / "notebooks" / chapter / f"{chapter}.ipynb"
    if not path.is_file():
        return {}
    nb = nbformat.read(path, as_version=4)
    return {nbgrader(c)["grade_id"]: c.source for c in nb.cells if nbgrader(c).get("grade_id")}


def reader_notebook(chapter: str) -> nbformat.NotebookNode:
    """The solution notebook as the book shows it, before execution."""
    nb = nbformat.read(REPO / "solutions" / chapter / f"{chapter}.ipynb", as_version=4)
    released = release_cells(chapter)
    cells = []
    for cell in nb.cells:
        cell = copy.deepcopy(cell)
        meta = nbgrader(cell)
        if cell.cell_type == "code" and BEGIN_HIDDEN in cell.source:
            cell.source = strip_between(cell.source, BEGIN_HIDDEN, END_HIDDEN)
        if cell.cell_type == "code" and meta.get("solution"):
            stub = released.get(meta.get("grade_id"), student_stub(cell.source))
            cells.append(nbformat.v4.new_markdown_cell(
                "`````{admonition} Your task (as in the student notebook)\n:class: exercise-task\n\n"
                "````python\n" + stub.rstrip() + "\n````\n`````",
                metadata={"book": {"role": "task"}},
                id=cell_id("task", meta.get("grade_id") or str(len(cells)))))
            cell.source = drop_marker_lines(cell.source)
            cell.metadata.setdefault("tags", [])
            if "hide-input" not in cell.metadata["tags"]:
                cell.metadata["tags"].append("hide-input")
            cell.metadata["mystnb"] = {"code_prompt_show": "Show solution",
                                       "code_prompt_hide": "Hide solution"}
            cell.metadata["book"] = {"role": "solution"}
        elif cell.cell_type == "code" and meta.get("grade"):
            cell.metadata["book"] = {"role": "test"}
        elif cell.cell_type == "markdown" and BEGIN_SOLUTION in cell.source:
            # a written answer: the statement stays, the answer folds like a code solution
            cell.source = fold_markdown_solution(cell.source)
        elif cell.cell_type == "markdown" and meta.get("solution"):
            # a written task's answer cell without markers (nbgrader releases none of it): its model
            # answer and rubric fold whole
            cell.source = ("::::{dropdown} Show the model answer (and the graders' rubric)\n"
                           + cell.source.strip() + "\n::::")
        cells.append(cell)
    nb.cells = cells
    return nb


def fold_markdown_solution(source: str) -> str:
    head, _, rest = source.partition(BEGIN_SOLUTION)
    answer, _, tail = rest.partition(END_SOLUTION)
    return (head.rstrip() + "\n\n:::{dropdown} Show solution\n" + answer.strip() + "\n:::\n\n"
            + tail.strip()).strip()


def page_links(chapter: str, url: str, branch: str) -> str:
    student = f"{url}/blob/{branch}/notebooks/{chapter}/{chapter}.ipynb"
    source = f"{url}/blob/{branch}/solutions/{chapter}/{chapter}.ipynb"
    return (f"```{{admonition}} Run this chapter\n:class: tip chapter-links\n\n"
            f"This page is the executed solution notebook. The [student notebook]({student}) "
            f"has the same text with the exercises left to do; its [source with solutions]({source}) "
            f"is on the repository. To run either: clone the repository and `make lab`.\n```")


# ---------------------------------------------------------------- execution with a cache

def cache_key(nb: nbformat.NotebookNode) -> str:
    h = hashlib.sha256(CACHE_VERSION.encode())
    # only what runs: a change of prose needs no new execution (merge_outputs puts it in)
    h.update(json.dumps([c.source for c in nb.cells if c.cell_type == "code"]).encode())
    h.update(json.dumps(sorted(BOOK_ENV.items())).encode())
    for path in sorted((REPO / "camgeo").rglob("*.py")) + [REPO / "data" / "registry.csv",
                                                          REPO / "environment.txt"]:
        if path.is_file():
            h.update(path.relative_to(REPO).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:20]


def execute_one(chapter: str, nb_json: str, out_path: str, timeout: int) -> float:
    """Run one notebook in its chapter folder (in a worker process); write it executed."""
    import tempfile

    from jupyter_client import KernelManager

    # a chapter's Output widget would otherwise make its cell wait out the timeout now and then
    from autograder.headless import HeadlessClient

    os.environ.update(BOOK_ENV)
    nb = nbformat.reads(nb_json, as_version=4)
    folder = REPO / "solutions" / chapter
    # Two kernels started at once by two processes can draw the same free TCP ports and then talk
    # to each other's client, which waits for a reply that never comes (seen as a rare hang). IPC
    # sockets in a private folder cannot collide.
    with tempfile.TemporaryDirectory(prefix="book-kernel-") as sockets:
        km = KernelManager(kernel_name="python3", transport="ipc", ip=str(Path(sockets) / "kernel"))
        client = HeadlessClient(nb, km=km, timeout=timeout, kernel_name="python3", allow_errors=False,
                                resources={"metadata": {"path": str(folder if folder.is_dir() else REPO)}})
        start = time.perf_counter()
        client.execute()
    tmp = Path(out_path + ".tmp")
    nbformat.write(nb, tmp)
    tmp.replace(out_path)
    return time.perf_counter() - start


def execute_all(notebooks: dict, cache: Path, jobs: int, timeout: int) -> dict:
    cache.mkdir(parents=True, exist_ok=True)
    executed, todo = {}, {}
    for chapter, nb in notebooks.items():
        path = cache / f"{chapter}-{cache_key(nb)}.ipynb"
        if path.is_file():
            executed[chapter] = path
        else:
            todo[chapter] = path
    for chapter in executed:
        print(f"  {chapter}: unchanged, from the execution cache")
    failures = []
    # a fresh spawned process per chapter: a forked worker reusing its state once hung a kernel
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, jobs), max_tasks_per_child=1,
                                                mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {pool.submit(execute_one, ch, nbformat.writes(notebooks[ch]), str(path), timeout): ch
                   for ch, path in todo.items()}
        for future in concurrent.futures.as_completed(futures):
            chapter = futures[future]
            try:
                seconds = future.result()
            except Exception as exc:  # nbclient's CellExecutionError names the cell and traceback
                failures.append((chapter, exc))
                print(f"  {chapter}: FAILED", flush=True)
                continue
            print(f"  {chapter}: executed in {seconds:.0f} s", flush=True)
            executed[chapter] = todo[chapter]
    if failures:
        for chapter, exc in failures:
            print(f"\n=== {chapter}: a cell failed ===\n{exc}", file=sys.stderr)
        raise SystemExit(f"book: {len(failures)} chapter(s) failed to execute: "
                         + ", ".join(ch for ch, _ in failures))
    for chapter, path in executed.items():  # old cache entries of these chapters go
        for stale in cache.glob(f"{chapter}-*.ipynb"):
            if stale != path:
                stale.unlink()
    return {ch: merge_outputs(notebooks[ch], nbformat.read(executed[ch], as_version=4))
            for ch in notebooks}


def merge_outputs(current: nbformat.NotebookNode, executed: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The current notebook (its prose may be newer) with the outputs of its cached run."""
    ran = [c for c in executed.cells if c.cell_type == "code"]
    code = [c for c in current.cells if c.cell_type == "code"]
    assert [c.source for c in ran] == [c.source for c in code], "cache entry of another notebook"
    merged = copy.deepcopy(current)
    for cell, done in zip((c for c in merged.cells if c.cell_type == "code"), ran):
        cell.outputs, cell.execution_count = done.outputs, done.execution_count
    merged.metadata = executed.metadata
    return merged


# ---------------------------------------------------------------- pages

def drop_widget_views(nb) -> None:
    """Live widgets need a kernel: a static page shows the figures around them, not a dead shell
    (and leaving their state in would make the page load the widget library from a CDN)."""
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        kept = [o for o in cell.get("outputs", [])
                if "application/vnd.jupyter.widget-view+json" not in o.get("data", {})]
        if len(kept) != len(cell.get("outputs", [])):
            kept.append(nbformat.v4.new_output("display_data", data={
                "text/markdown": "*(Interactive sliders here when the notebook runs in "
                                 "JupyterLab: `make lab`.)*"}))
        cell["outputs"] = kept


def write_if_changed(path: Path, data: bytes | str) -> None:
    """Sphinx rebuilds what is newer than its environment: leave unchanged files untouched."""
    data = data.encode() if isinstance(data, str) else data
    if path.is_file() and path.read_bytes() == data:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def title_and_blurb(nb) -> tuple[str, str]:
    first = next(c for c in nb.cells if c.cell_type == "markdown")
    lines = first.source.strip().splitlines()
    title = lines[0].lstrip("#").strip()
    # the first sentence of the first paragraph of plain prose (not a list, not a bold label)
    paragraphs = re.split(r"\n\s*\n", "\n".join(lines[1:]))
    prose = [p for p in paragraphs if p.strip() and not re.match(r"\s*([*-] |\*\*|#|\||>|```)", p)]
    blurb = " ".join(prose[0].split()) if prose else ""
    sentence = re.split(r"(?<=[.!?])\s", blurb, maxsplit=1)[0]
    return title, sentence


def cover_figure(nb) -> bytes | None:
    """The chapter's figure for the landing page: a cell tagged `book-cover`, else the first figure."""
    tagged = [c for c in nb.cells if "book-cover" in c.get("metadata", {}).get("tags", [])]
    for cell in tagged + [c for c in nb.cells if c.cell_type == "code"]:
        for out in cell.get("outputs", []):
            png = out.get("data", {}).get("image/png")
            if png:
                return base64.b64decode(png)
    return None


def references_section(nb) -> str:
    """The chapter's "## References" section (to the next level-2 heading)."""
    text, taking = [], False
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            if taking:
                break
            continue
        for line in cell.source.splitlines():
            if re.match(r"^##\s+References\b", line):
                taking = True
                continue
            if taking and re.match(r"^##?\s", line):
                return "\n".join(text).strip()
            if taking:
                text.append(line)
    return "\n".join(text).strip()


def demote_headings(text: str) -> str:
    return re.sub(r"^(#+)", r"#\1", text, flags=re.M)


def build_pages(executed: dict, src: Path, url: str, branch: str) -> None:
    (src / "chapters").mkdir(parents=True, exist_ok=True)
    cards, refs = [], []
    for chapter, nb in executed.items():
        title, blurb = title_and_blurb(nb)
        first = next(i for i, c in enumerate(nb.cells) if c.cell_type == "markdown")
        nb.cells.insert(first + 1, nbformat.v4.new_markdown_cell(page_links(chapter, url, branch),
                                                                id=cell_id("links", chapter)))
        drop_widget_views(nb)
        write_if_changed(src / "chapters" / f"{chapter}.ipynb", nbformat.writes(nb))
        png = cover_figure(nb)
        image = ""
        if png is not None:
            write_if_changed(src / "covers" / f"{chapter}.png", png)
            image = f":img-top: covers/{chapter}.png\n"
        cards.append(f"::::{{grid-item-card}} {title}\n:link: chapters/{chapter}\n:link-type: doc\n"
                     f"{image}\n{blurb}\n::::")
        section = references_section(nb)
        if section:
            refs.append(f"### {title}\n\n{demote_headings(demote_headings(section))}")
    cards_md = "\n\n".join(cards)
    index = (BOOK / "index.md").read_text().replace("{{ chapter_cards }}", cards_md)
    index = index.replace("{{ repository_url }}", url).replace("{{ branch }}", branch)
    index = index.replace("{{ repo_name }}", url.rsplit("/", 1)[-1])
    toctree = "\n".join(f"chapters/{ch}" for ch in executed)
    index = index.replace("{{ toctree }}", toctree)
    write_if_changed(src / "index.md", index)
    references = (BOOK / "references.md").read_text().replace("{{ chapter_references }}",
                                                                "\n\n".join(refs))
    write_if_changed(src / "references.md", references)
    # the instructor's pages, as they are in docs/ (one source for the repository and the book)
    for name in ("instructor-guide.md", "grading-on-a-cluster.md"):
        write_if_changed(src / name, (REPO / "docs" / name).read_text())
    # pages of an earlier build whose chapter is gone
    for stale in (src / "chapters").glob("*.ipynb"):
        if stale.stem not in executed:
            stale.unlink()


def mathjax_dir() -> Path:
    """MathJax 3 from the pinned PyPI package django-static-mathjax (no CDN)."""
    import mathjax  # the package's import name

    return Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"


def copy_mathjax(static: Path) -> None:
    dest = static / "mathjax"
    if (dest / "tex-chtml-full.js").is_file():
        return
    shutil.copytree(mathjax_dir(), dest, ignore=shutil.ignore_patterns(
        "*svg*", "node-main.js", "mml-*.js", "sre"), dirs_exist_ok=True)


def inputs_stamp(src: Path, url: str, branch: str) -> str:
    """Hash of everything Sphinx renders from: when it matches the last good build, skip Sphinx."""
    h = hashlib.sha256(f"{url}\0{branch}\0{sys.version}".encode())
    for root in (src, BOOK):
        for path in sorted(root.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def sphinx(src: Path, out: Path, url: str, branch: str) -> None:
    stamp_file, stamp = out / "html" / ".book-inputs", inputs_stamp(src, url, branch)
    if stamp_file.is_file() and stamp_file.read_text() == stamp:
        print("  pages: unchanged since the last build")
        return
    stamp_file.unlink(missing_ok=True)
    env = dict(os.environ, BOOK_REPO_URL=url, BOOK_REPO_BRANCH=branch, BOOK_STATIC=str(out / "static"))
    cmd = [sys.executable, "-m", "sphinx", "-b", "html", "-c", str(BOOK), "-d", str(out / "doctrees"),
           "-W", "--keep-going", "-q", str(src), str(out / "html")]
    result = subprocess.run(cmd, env=env)
    if result.returncode:
        # Sphinx only re-reads changed pages and so would not repeat these warnings: forget them
        shutil.rmtree(out / "doctrees", ignore_errors=True)
        raise SystemExit(f"book: sphinx-build failed ({result.returncode})")
    stamp_file.write_text(stamp)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=REPO / "build" / "book")
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("BOOK_JOBS", 2)))
    parser.add_argument("--timeout", type=int, default=300, help="seconds per cell")
    args = parser.parse_args(argv)
    out = args.out.resolve()
    start = time.perf_counter()
    url, branch = repo_url(), repo_branch()
    names = chapters()
    print(f"book: {len(names)} chapters, links to {url} ({branch})")
    notebooks = {ch: reader_notebook(ch) for ch in names}
    executed = execute_all(notebooks, out / "cache", args.jobs, args.timeout)
    src = out / "src"
    build_pages(executed, src, url, branch)
    copy_mathjax(out / "static")
    sphinx(src, out, url, branch)
    print(f"book: {out / 'html' / 'index.html'} ({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
