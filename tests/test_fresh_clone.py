"""The test suite on a fresh clone elsewhere: the mirror only when it exists, else downloads,
and offline without a mirror the data tests skip with a message naming CAMGEO_DATA_MIRROR."""
import hashlib
import http.server
import os
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import conftest

HERE = Path(__file__).resolve().parent


def test_data_source_rules(tmp_path):
    shared = tmp_path / "shared"
    env = {}
    assert conftest.data_source(env, shared, lambda: True) == "download" and conftest.MIRROR_ENV not in env
    assert conftest.data_source(env, shared, lambda: False) == "offline" and conftest.MIRROR_ENV not in env
    shared.mkdir()
    assert conftest.data_source(env, shared, lambda: False) == "mirror" and env[conftest.MIRROR_ENV] == str(shared)
    mine = {conftest.MIRROR_ENV: "/my/mirror"}
    assert conftest.data_source(mine, shared, lambda: False) == "mirror" and mine[conftest.MIRROR_ENV] == "/my/mirror"


def _pytest(test_file, env_extra, tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("CAMGEO_DATA_MIRROR", "CAMGEO_DATA_CACHE",
                                                            "PYTEST_XDIST_WORKER", "PYTEST_ADDOPTS")}
    env.update(env_extra)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE), str(HERE.parent)])
    return subprocess.run([sys.executable, "-m", "pytest", "-rs", "-p", "no:cacheprovider", "-p", "conftest",
                           "-p", "no:xdist", str(test_file)], capture_output=True, text=True, env=env,
                          cwd=tmp_path, timeout=300)


def test_offline_without_mirror_skips_naming_the_variable(tmp_path):
    test = tmp_path / "test_needs_data.py"
    test.write_text(textwrap.dedent("""
        from camgeo import data

        def test_zhang():
            data.load_zhang1998(images=False)
    """))
    r = _pytest(test, {"CAMGEO_TEST_SHARED_DATA": str(tmp_path / "no-such-mirror"), "CAMGEO_TEST_NETWORK": "off"},
                tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "1 skipped" in out and "CAMGEO_DATA_MIRROR" in out, out
    assert "camgeo data: offline" in out


def test_without_mirror_downloads_into_a_temporary_cache(tmp_path):
    """No mirror and online: fetch downloads (here from a local HTTP server) into a temp cache."""
    served = tmp_path / "www"
    served.mkdir()
    payload = b"0.0 0.0\n1.0 0.5\n"
    (served / "points.txt").write_bytes(payload)
    handler = lambda *a, **k: http.server.SimpleHTTPRequestHandler(*a, directory=str(served), **k)  # noqa: E731
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        test = tmp_path / "test_download.py"
        test.write_text(textwrap.dedent("""
            import os, tempfile
            from pathlib import Path
            from camgeo import data

            def test_fetch():
                assert "CAMGEO_DATA_MIRROR" not in os.environ
                cache = Path(os.environ["CAMGEO_DATA_CACHE"])
                assert Path(tempfile.gettempdir()) in cache.parents
                reg = {("demo", "points.txt"): data.RegistryEntry("demo", "points.txt",
                       "http://127.0.0.1:%d/points.txt", "%s", "test", "test")}
                p = data.fetch("demo", "points.txt", registry=reg)
                assert cache in p.parents and p.read_bytes() == %r
        """ % (httpd.server_address[1], hashlib.sha256(payload).hexdigest(), payload)))
        r = _pytest(test, {"CAMGEO_TEST_SHARED_DATA": str(tmp_path / "no-such-mirror"), "CAMGEO_TEST_NETWORK": "on"},
                    tmp_path)
    finally:
        httpd.shutdown()
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "1 passed" in out, out
    assert "camgeo data: download" in out


def test_mirror_used_when_it_exists(tmp_path):
    mirror = tmp_path / "shared"
    (mirror / "demo").mkdir(parents=True)
    (mirror / "demo" / "a.txt").write_bytes(b"abc")
    test = tmp_path / "test_mirror.py"
    test.write_text(textwrap.dedent("""
        import os
        from camgeo import data

        def test_fetch():
            assert os.environ["CAMGEO_DATA_MIRROR"] == %r
            reg = {("demo", "a.txt"): data.RegistryEntry("demo", "a.txt", "https://invalid.example/a.txt",
                   %r, "test", "test")}
            assert data.fetch("demo", "a.txt", registry=reg).read_bytes() == b"abc"
    """ % (str(mirror.resolve()), hashlib.sha256(b"abc").hexdigest())))
    r = _pytest(test, {"CAMGEO_TEST_SHARED_DATA": str(mirror), "CAMGEO_TEST_NETWORK": "off"}, tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "1 passed" in out, out
    assert "camgeo data: mirror" in out
