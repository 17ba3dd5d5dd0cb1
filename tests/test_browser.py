"""The course in a real browser: the static book, and JupyterLab as a student meets it.

Playwright (PyPI) drives Debian's chromium (`apt-get install chromium`; `make test` installs it
when run as root): Playwright's own browser download is not used. Without chromium or
Playwright these tests are skipped with a message that says what to install.

The tests share one browser, one build of the book (tests/book_build.py) and one JupyterLab
server; under pytest-xdist they stay in one worker (xdist_group "browser", --dist loadgroup).
Screenshots go to build/test-artifacts/browser/ (git-ignored).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import time
import urllib.request
from pathlib import Path

import nbformat
import pytest

from book_build import REPO, book_script, build_book
from conftest import chapters

playwright_api = pytest.importorskip(
    "playwright.sync_api", reason="Playwright is missing: .venv/bin/pip install -r environment.txt")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if not CHROMIUM:
    pytest.skip("chromium is missing: install Debian's chromium (sudo apt-get install -y chromium; "
                "`make test` does it when run as root)", allow_module_level=True)

pytestmark = pytest.mark.xdist_group("browser")
ARTIFACTS = REPO / "build" / "test-artifacts" / "browser"
CHAPTERS = chapters()
book = book_script()  # book/build.py

# Console messages that are not faults of the page: Chromium's own notes about file:// pages.
BENIGN_CONSOLE = re.compile(r"favicon|DevTools|Autofocus processing")


@pytest.fixture(scope="module")
def browser():
    with playwright_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-gpu"])
        yield browser
        browser.close()


@pytest.fixture
def page(browser):
    context = browser.new_context(viewport={"width": 1280, "height": 1400})
    page = context.new_page()
    page.console_errors = []
    page.on("console", lambda m: m.type == "error" and not BENIGN_CONSOLE.search(m.text)
            and page.console_errors.append(m.text))
    page.on("pageerror", lambda e: page.console_errors.append(f"uncaught: {e}"))
    yield page
    context.close()


# ------------------------------------------------------------------------------ the book

@pytest.fixture(scope="module")
def site():
    return build_book()["html"]


def open_book_page(page, path: Path):
    page.goto(path.as_uri())
    page.wait_for_load_state("load")
    # Sphinx loads MathJax on pages with maths; MathJax 3 resolves startup.promise once typeset
    if page.locator("script[src*='mathjax']").count():
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                               timeout=30000)
        page.evaluate("() => MathJax.startup.promise")
    page.evaluate("""() => Promise.all([...document.images].map(img => img.complete ? null :
                      new Promise(done => { img.onload = img.onerror = done; })))""")


RAW_TEX = r"/\\\(|\\\)|\\\[|\\\]|\$\$|\\begin\{|\\frac\{|\\mathbf\{|(^|[^\w$])\$[^$\s][^$\n]{0,80}\$/"
PROSE_TEXT = """() => {
    const main = document.querySelector('main') || document.body;
    const copy = main.cloneNode(true);
    copy.querySelectorAll('pre, code, mjx-container, script, style, .highlight, .cell_output .output')
        .forEach(n => n.remove());
    return copy.textContent;
}"""


@pytest.mark.parametrize("name", ["index", "references"] + [f"chapters/{c}" for c in CHAPTERS])
def test_book_page_loads_clean_typeset_and_with_every_image(page, site, name):
    open_book_page(page, site / f"{name}.html")
    assert not page.console_errors, f"{name}: console errors {page.console_errors[:5]}"
    broken = page.evaluate("() => [...document.images].filter(i => !(i.naturalWidth > 0)).map(i => i.src)")
    assert not broken, f"{name}: images that did not load: {broken[:5]}"
    assert page.locator("mjx-merror").count() == 0, f"{name}: MathJax reports TeX errors"
    prose = page.evaluate(PROSE_TEXT)
    raw = re.findall(RAW_TEX.strip("/"), prose)
    assert not raw, f"{name}: raw TeX left after typesetting, e.g. {raw[:5]}"
    if name.startswith("chapters/"):
        assert page.locator("mjx-container").count() > 0, f"{name}: no typeset maths at all"
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / f"book-{Path(name).name}.png"))


def test_book_solution_toggle_hides_and_shows_the_code(page, site):
    open_book_page(page, site / "chapters" / "01_frames.html")
    fold = page.locator("details.hide.above-input").first
    code = fold.locator(".cell_input pre")
    assert not code.is_visible(), "the worked solution is shown before the reader asks for it"
    fold.locator("summary").click()
    code.wait_for(state="visible")
    assert "def to_homogeneous" in code.inner_text()
    fold.locator("summary").click()
    code.wait_for(state="hidden")


@pytest.mark.parametrize("word, chapter", [("Plücker", "05_plucker"), ("Levenberg", "06_photogrammetry")])
def test_book_search_finds(page, site, word, chapter):
    page.goto((site / "search.html").as_uri() + f"?q={word}")
    results = page.locator("#search-results ul.search li a")
    results.first.wait_for(timeout=30000)
    hrefs = [results.nth(i).get_attribute("href") for i in range(results.count())]
    assert any(chapter in h for h in hrefs), f"searching {word!r} does not find chapter {chapter}: {hrefs}"
    assert not page.console_errors, page.console_errors


# ------------------------------------------------------------------------------ JupyterLab

def lab_command() -> list[str]:
    """The command `make lab` runs (its recipe's last line, as make prints it)."""
    out = subprocess.run(["make", "-n", "-s", "--no-print-directory", "lab"], cwd=REPO,
                         capture_output=True, text=True, check=True).stdout
    line = [l for l in out.splitlines() if re.search(r"jupyter\S* lab\b", l)][-1]
    return shlex.split(line)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """JupyterLab started as `make lab` starts it, in a copy of the course's student side.

    The command is the one `make lab` runs, plus a free loopback port and a token. It runs in a
    throw-away folder laid out like the repository (notebooks/, nbgrader_config.py, .venv) so
    that what the tests type, and nbgrader's save before "Validate", never touch notebooks/.
    Autosave is off and the notebook renders every cell (no windowing) for the tests to read.
    """
    root = tmp_path_factory.mktemp("course")
    shutil.copytree(REPO / "notebooks", root / "notebooks")
    shutil.copy(REPO / "nbgrader_config.py", root)
    (root / ".venv").symlink_to(REPO / ".venv")
    settings = root / "lab-settings"
    for plugin, values in {"@jupyterlab/docmanager-extension/plugin": {"autosave": False},
                           "@jupyterlab/notebook-extension/tracker": {"windowingMode": "none"},
                           "@jupyterlab/apputils-extension/notification": {"fetchNews": "false",
                                                                            "checkForUpdates": False}}.items():
        path = settings / f"{plugin}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    port, token = free_port(), "camgeo-" + os.urandom(8).hex()
    env = dict(os.environ, JUPYTERLAB_SETTINGS_DIR=str(settings),
               JUPYTERLAB_WORKSPACES_DIR=str(root / "lab-workspaces"),
               JUPYTER_RUNTIME_DIR=str(root / "runtime"), MPLBACKEND="module://matplotlib_inline.backend_inline")
    cmd = lab_command() + ["--no-browser", f"--port={port}", "--ServerApp.port_retries=0",
                           "--ServerApp.ip=127.0.0.1", f"--IdentityProvider.token={token}"]
    log = open(root / "lab.log", "w")
    proc = subprocess.Popen(cmd, cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.time() + 90
        while True:
            try:
                with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=5):
                    break
            except OSError:
                if proc.poll() is not None or time.time() > deadline:
                    log = (root / "lab.log").read_text()[-3000:]
                    raise AssertionError(f"JupyterLab did not start: {log}") from None
                time.sleep(0.5)
        yield {"base": base, "token": token, "root": root, "cmd": cmd}
    finally:
        os.killpg(proc.pid, signal.SIGTERM)  # the server we started, and its kernels
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
        log.close()


PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden)"


def open_notebook(page, lab, path: str):
    # ?reset: a fresh workspace, not the notebooks an earlier test left open
    page.goto(f"{lab['base']}/lab/tree/{path}?reset&token={lab['token']}")
    page.locator(f"{PANEL} .jp-Notebook .jp-Cell").first.wait_for(timeout=90000)
    page.locator(f"{PANEL} .jp-Spinner").wait_for(state="hidden", timeout=90000)
    # the kernel is ready when the status bar reads "| Idle" (a kernel chooser may ask first)
    deadline = time.time() + 90
    while not page.locator(".jp-StatusBar-Item", has_text=re.compile(r"\|\s*Idle")).count():
        dialog = page.locator(".jp-Dialog")
        if dialog.count() and "kernel" in dialog.inner_text().lower():
            dialog.locator(".jp-mod-accept").click()
        assert time.time() < deadline, "the notebook's kernel did not start"
        time.sleep(0.3)


def cells(page):
    return page.locator(f"{PANEL} .jp-Notebook .jp-Cell")


def wait_ran(page, index: int, timeout: float = 120):
    """Wait until cell `index` has run (its prompt shows a number, not [*] or [ ])."""
    prompt = cells(page).nth(index).locator(".jp-InputPrompt")
    deadline = time.time() + timeout
    while not re.search(r"\[\d+\]", prompt.inner_text()):
        if time.time() > deadline:
            raise AssertionError(f"cell {index} did not finish: prompt {prompt.inner_text()!r}")
        time.sleep(0.2)


def run_cell(page, index: int):
    cell = cells(page).nth(index)
    prompt = cell.locator(".jp-InputPrompt")
    before = prompt.inner_text()
    for _ in range(3):  # a key press can land before the notebook has focus: press again
        prompt.click()  # selects the cell in command mode
        page.keyboard.press("Escape")
        page.keyboard.press("Control+Enter")
        try:
            page.wait_for_function("([el, old]) => el.textContent.trim() !== old.trim()",
                                   arg=[prompt.element_handle(), before], timeout=10000)
            break
        except playwright_api.TimeoutError:
            continue
    wait_ran(page, index)


def type_into(page, index: int, code: str):
    editor = cells(page).nth(index).locator(".cm-content")
    editor.click()
    page.keyboard.press("Control+a")
    page.keyboard.press("Delete")
    page.keyboard.insert_text(code)
    page.keyboard.press("Escape")


def output_text(page, index: int) -> str:
    return cells(page).nth(index).locator(".jp-OutputArea").inner_text()


def notebook_cells(chapter: str, folder: str = "notebooks"):
    return nbformat.read(REPO / folder / chapter / f"{chapter}.ipynb", as_version=4).cells


def test_lab_is_the_make_lab_command(lab):
    assert lab["cmd"][:2] == [".venv/bin/jupyter", "lab"] and "--ServerApp.root_dir=notebooks" in lab["cmd"]


def test_lab_chapter_00_runs_all_without_errors(page, lab):
    # chapter 00's quick checks are answer cells: a student answers them, then runs everything
    answers = {book.nbgrader(c).get("grade_id"): book.drop_marker_lines(c.source)
               for c in notebook_cells("00_conventions", "solutions") if book.nbgrader(c).get("solution")}
    copy = lab["root"] / "notebooks" / "00_conventions" / "00_conventions.ipynb"
    nb = nbformat.read(copy, as_version=4)
    for c in nb.cells:
        if c.cell_type == "code" and book.nbgrader(c).get("grade_id") in answers:
            c.source = answers[book.nbgrader(c)["grade_id"]]
    nbformat.write(nb, copy)
    open_notebook(page, lab, "00_conventions/00_conventions.ipynb")
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^Run All Cells$")).click()
    code = [i for i, c in enumerate(notebook_cells("00_conventions")) if c.cell_type == "code"]
    for i in code:
        wait_ran(page, i)
    errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").all_inner_texts()
    assert not [e for e in errors if "Traceback" in e or "Error" in e], errors[:3]
    assert page.locator(".jp-OutputArea-output", has_text="Traceback").count() == 0
    assert page.locator(".jp-MarkdownOutput mjx-container").count() > 0, "the maths is not typeset"
    # chapter 00 draws no figures; any it gets must load
    assert page.evaluate("() => [...document.querySelectorAll('.jp-RenderedImage img')]"
                         ".every(i => i.naturalWidth > 0)")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "lab-00_conventions.png"))
    assert not page.console_errors, page.console_errors[:5]


# The first exercise of chapter 01 and an answer with the classic mistake (a row of ones appended
# under the batch instead of a column beside it); its visible test names that mistake.
FIRST_EXERCISE = "to_homogeneous"
WRONG_ANSWER = '''def to_homogeneous(X):
    X = np.asarray(X, dtype=float)
    return np.concatenate([X, np.ones((1,) + X.shape[1:])], axis=0)'''
WRONG_MESSAGE = "did you append a row instead of a column?"


def test_lab_chapter_01_first_exercise_passes_then_shows_the_diagnostic(page, lab):
    released = notebook_cells("01_frames")
    solution = next(i for i, c in enumerate(released) if book.nbgrader(c).get("solution"))
    assert book.nbgrader(released[solution])["grade_id"] == FIRST_EXERCISE
    test = solution + 1
    answer = next(book.drop_marker_lines(c.source) for c in notebook_cells("01_frames", "solutions")
                  if book.nbgrader(c).get("grade_id") == FIRST_EXERCISE)
    open_notebook(page, lab, "01_frames/01_frames.ipynb")
    for i, c in enumerate(released[:solution]):  # what comes before the exercise, as a student runs it
        if c.cell_type == "code":
            run_cell(page, i)
            assert "Traceback" not in output_text(page, i), f"cell {i}: {output_text(page, i)[:500]}"
    type_into(page, solution, answer)
    run_cell(page, solution)
    run_cell(page, test)
    assert "Error" not in output_text(page, test), f"a correct answer fails: {output_text(page, test)[:800]}"
    type_into(page, solution, WRONG_ANSWER)
    run_cell(page, solution)
    run_cell(page, test)
    shown = output_text(page, test)
    assert "AssertionError" in shown and WRONG_MESSAGE in shown, shown[:800]
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    cells(page).nth(test).screenshot(path=str(ARTIFACTS / "lab-01_frames-diagnostic.png"))


def test_lab_chapter_02_gimbal_lock_sliders_change_the_figure(page, lab):
    released = notebook_cells("02_rotations")
    solutions = {book.nbgrader(c).get("grade_id"): book.drop_marker_lines(c.source)
                 for c in notebook_cells("02_rotations", "solutions") if book.nbgrader(c).get("solution")}
    slider_cell = next(i for i, c in enumerate(released) if "widgets.interact" in c.source)
    view_cell = next(i for i, c in enumerate(released) if c.source.lstrip().startswith("def gimbal_view"))
    # the figure needs the student's answers to these exercises (the cells the sliders call into)
    needed = {"elementary_rotation", "euler_to_matrix"}
    open_notebook(page, lab, "02_rotations/02_rotations.ipynb")
    for i, c in enumerate(released[:slider_cell + 1]):
        gid = book.nbgrader(c).get("grade_id")
        if c.cell_type != "code" or (book.nbgrader(c).get("grade") and not book.nbgrader(c).get("solution")):
            continue
        if gid in needed:
            type_into(page, i, solutions[gid])
        if gid in needed or "imports" in c.metadata.get("tags", []) or i in (view_cell, slider_cell) \
                or c.source.lstrip().startswith("def pose("):
            run_cell(page, i)
    sliders = cells(page).nth(slider_cell).locator(".widget-slider")
    sliders.first.wait_for(timeout=30000)
    assert sliders.count() == 3, "three sliders: alpha, beta, gamma"
    image = cells(page).nth(slider_cell).locator(".jp-OutputArea img")
    image.first.wait_for(timeout=30000)
    before = image.first.get_attribute("src")
    assert page.evaluate("(img) => img.naturalWidth > 0", image.first.element_handle())
    readout = sliders.nth(1).locator(".widget-readout")
    start_value = float(readout.inner_text())
    handle = sliders.nth(1).locator(".noUi-handle, .slider-handle, [role='slider']").first
    handle.focus()
    for _ in range(5):
        page.keyboard.press("ArrowRight")
    page.wait_for_function("(el) => Math.abs(parseFloat(el.textContent) - %r) > 0.04" % start_value,
                           arg=readout.element_handle(), timeout=30000)
    # the kernel redraws for each step: wait until the figure stops changing, then compare
    deadline, last, stable_since = time.time() + 60, None, time.time()
    while time.time() < deadline:
        src = image.first.get_attribute("src") if image.count() else None
        if src != last:
            last, stable_since = src, time.time()
        elif src and time.time() - stable_since > 2.0:
            break
        time.sleep(0.2)
    assert last and last != before, "moving the beta slider did not change the figure"
    assert page.evaluate("(img) => img.naturalWidth > 0", image.first.element_handle())
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    cells(page).nth(slider_cell).screenshot(path=str(ARTIFACTS / "lab-02_rotations-gimbal.png"))


def failed_cells(report: str) -> list[str]:
    """First source line of each cell a validation report says failed."""
    lines = report.splitlines()
    out = []
    for i, line in enumerate(lines):
        if line.strip() == "The following cell failed:":
            out.append(next(l.strip() for l in lines[i + 1:] if l.strip())[:60])
    return out


def test_lab_nbgrader_extensions_load_and_validate_reports_as_the_cli(page, lab):
    chapter = "04_distortion"
    notebook = lab["root"] / "notebooks" / chapter / f"{chapter}.ipynb"
    cli = subprocess.run([str(REPO / ".venv" / "bin" / "nbgrader"), "validate", str(notebook)],
                         capture_output=True, text=True, cwd=lab["root"], timeout=300)
    verdict = re.search(r"VALIDATION FAILED ON (\d+) CELL\(S\)|Success! Your notebook passes all the tests\.",
                        cli.stdout)
    assert verdict, cli.stdout[-2000:] + cli.stderr[-2000:]
    open_notebook(page, lab, f"{chapter}/{chapter}.ipynb")
    config = json.loads(page.locator("#jupyter-config-data").text_content())
    federated = {e["name"] for e in config.get("federated_extensions", [])}
    assert "@jupyter/nbgrader" in federated, f"nbgrader's lab extension is not loaded: {sorted(federated)}"
    assert not [d for d in config.get("disabledExtensions", []) if "nbgrader" in d]
    page.locator(".lm-MenuBar-itemLabel", has_text="Nbgrader").first.wait_for(timeout=30000)
    page.locator(f"{PANEL} .validate-button").first.click()
    dialog = page.locator(".jp-Dialog", has_text="Validation Results")
    dialog.wait_for(timeout=300000)
    shown = dialog.inner_text()
    # The CLI heads its report with the verdict; the dialog lists the same failing cells
    # (or the same success message), each with its source and error.
    cli_failed = failed_cells(cli.stdout)
    assert failed_cells(shown) == cli_failed, f"the CLI reports {cli_failed}, JupyterLab {failed_cells(shown)}"
    if verdict.group(1):
        assert len(cli_failed) == int(verdict.group(1)) > 0
        assert "NotImplementedError" in shown
    else:
        assert verdict.group(0) in " ".join(shown.split())
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "lab-nbgrader-validate.png"))
    assert not [e for e in page.console_errors if "nbgrader" in e.lower()], page.console_errors
