"""The data layer: registry, checksums, mirror, cache, and Zhang's data as arrays."""

import hashlib
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from camgeo import data
from conftest import REPO, SHARED_DATA


def test_registry_lists_every_mirrored_zhang_file_with_its_published_checksum():
    registry = data.read_registry()
    sums = dict(
        reversed(line.split()) for line in (SHARED_DATA / "zhang1998" / "SHA256SUMS").read_text().splitlines()
    )
    listed = {path: entry.sha256 for (dataset, path), entry in registry.items() if dataset == "zhang1998"}
    assert listed == sums
    for (dataset, _path), entry in registry.items():
        assert entry.url.startswith("https://") and entry.citation and entry.source
        pin = {"zhang1998": "/efc61433bd3d5b20cd7054f94e0cfa0aecf0b6c6/",
               "opencv_left": "/opencv/opencv/4.10.0/"}[dataset]
        assert pin in entry.url, "URLs must pin a commit or a release tag"


def test_no_data_file_is_committed():
    committed = {p.name for p in (REPO / "data").rglob("*") if p.is_file() and "cache" not in p.parts}
    assert committed <= {"registry.csv", "README.md"}, committed


def test_zhang_data_load_as_arrays():
    z = data.load_zhang1998()
    assert z.model.shape == (256, 2) and z.observed.shape == (5, 256, 2)
    assert z.images.shape == (5, 480, 640) and z.images.dtype == np.uint8
    # first square of Model.txt: (0,-0.5) (0.5,-0.5) (0.5,0) (0,0)
    np.testing.assert_allclose(z.model[:4], [[0, -0.5], [0.5, -0.5], [0.5, 0], [0, 0]])
    assert z.observed[0, 0, 0] == pytest.approx(63.43921044061905)
    assert z.published["alpha"] == pytest.approx(832.5) and z.published["gamma"] == pytest.approx(0.204494)
    R = z.published["rotations"]
    np.testing.assert_allclose(R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), (5, 3, 3)), atol=1e-4)
    assert z.published["translations"].shape == (5, 3)
    assert "Zhang" in z.citation


def test_cached_files_match_their_checksums():
    path = data.fetch("zhang1998", "data3.txt")
    assert Path(os.environ["CAMGEO_DATA_CACHE"]) in path.parents
    assert hashlib.sha256(path.read_bytes()).hexdigest() == data.read_registry()[("zhang1998", "data3.txt")].sha256


@pytest.fixture
def corrupt_mirror(tmp_path, monkeypatch):
    """A private mirror and cache, so the real ones are never damaged."""
    mirror = tmp_path / "mirror"
    shutil.copytree(SHARED_DATA / "zhang1998", mirror / "zhang1998")
    for p in mirror.rglob("*"):
        p.chmod(0o644 if p.is_file() else 0o755)
    monkeypatch.setenv(data.MIRROR_ENV, str(mirror))
    monkeypatch.setenv(data.CACHE_ENV, str(tmp_path / "cache"))
    return mirror / "zhang1998"


def test_altered_file_fails_naming_file_and_both_checksums_and_leaves_nothing(corrupt_mirror):
    target = corrupt_mirror / "data2.txt"
    target.write_bytes(target.read_bytes().replace(b"1", b"7", 1))
    actual = hashlib.sha256(target.read_bytes()).hexdigest()
    expected = data.read_registry()[("zhang1998", "data2.txt")].sha256
    with pytest.raises(data.DataError) as err:
        data.fetch("zhang1998", "data2.txt")
    message = str(err.value)
    assert "data2.txt" in message and expected in message and actual in message
    cached = list((Path(os.environ[data.CACHE_ENV]) / "zhang1998").glob("*"))
    assert cached == [], f"half-written files left in the cache: {cached}"


def test_truncated_file_fails(corrupt_mirror):
    target = corrupt_mirror / "images" / "CalibIm4.gif"
    target.write_bytes(target.read_bytes()[:1000])
    with pytest.raises(data.DataError, match="CalibIm4.gif"):
        data.fetch("zhang1998", "images/CalibIm4.gif")


def test_missing_file_fails_naming_it(corrupt_mirror):
    (corrupt_mirror / "Model.txt").unlink()
    with pytest.raises(data.DataError, match="Model.txt"):
        data.fetch("zhang1998", "Model.txt")


def test_a_cached_file_altered_later_is_fetched_again(corrupt_mirror):
    path = data.fetch("zhang1998", "data1.txt")
    path.write_text("tampered")
    again = data.fetch("zhang1998", "data1.txt")
    assert hashlib.sha256(again.read_bytes()).hexdigest() == data.read_registry()[("zhang1998", "data1.txt")].sha256
