"""Real data, downloaded by URL and verified by sha256.

Every file the course uses is listed in ``data/registry.csv`` (dataset, path, URL, sha256,
source, citation). :func:`fetch` downloads a file into a cache that git ignores and checks
its hash; pooch does the download, writes to a temporary file and only moves it into the
cache once the hash matches, so a failed or altered download never stays behind.

Two environment variables change where files come from and go to:

``CAMGEO_DATA_MIRROR``
    A local folder laid out as ``<mirror>/<dataset>/<path>``. When set, files are copied
    from there instead of downloaded (the tests point it at ``../shared/data``); the same
    checksums apply.
``CAMGEO_DATA_CACHE``
    The cache folder (default: ``data/cache`` in the repository).
"""

from __future__ import annotations

import csv
import dataclasses
import os
import re
import shutil
from pathlib import Path

import numpy as np

MIRROR_ENV = "CAMGEO_DATA_MIRROR"
CACHE_ENV = "CAMGEO_DATA_CACHE"

_REPO_ROOT = Path(__file__).resolve().parent.parent
REGISTRY_PATH = _REPO_ROOT / "data" / "registry.csv"


class DataError(RuntimeError):
    """A data file is missing, truncated or altered."""


@dataclasses.dataclass(frozen=True)
class RegistryEntry:
    dataset: str
    path: str
    url: str
    sha256: str
    source: str
    citation: str


def read_registry(path: Path | str = REGISTRY_PATH) -> dict[tuple[str, str], RegistryEntry]:
    """Read the registry into a dict keyed by ``(dataset, path)``."""
    with open(path, newline="", encoding="utf-8") as handle:
        rows = [RegistryEntry(**row) for row in csv.DictReader(handle)]
    return {(row.dataset, row.path): row for row in rows}


def cache_dir() -> Path:
    """The folder downloads are cached in (``CAMGEO_DATA_CACHE`` or ``data/cache``)."""
    return Path(os.environ.get(CACHE_ENV, _REPO_ROOT / "data" / "cache"))


def _copy_from_mirror(source: Path):
    """A pooch downloader that copies ``source`` to the temporary file pooch gives it."""

    def download(url, output_file, pooch_instance, check_only=False):
        if check_only:
            return source.is_file()
        if not source.is_file():
            raise DataError(
                f"{source.name}: not found in the local mirror at {source} "
                f"(set by {MIRROR_ENV}); its public copy is {url}"
            )
        shutil.copyfile(source, output_file)

    return download


def fetch(dataset: str, path: str, registry: dict | None = None) -> Path:
    """Return the local path of one registered file, downloading and verifying it first.

    Raises :class:`DataError` naming the file and both checksums when the content does
    not match the registry, and when the file cannot be found.
    """
    import pooch  # imported here so that reading the registry needs no network stack

    registry = read_registry() if registry is None else registry
    try:
        entry = registry[(dataset, path)]
    except KeyError:
        raise DataError(f"{dataset}/{path} is not in the data registry {REGISTRY_PATH}") from None
    target = cache_dir() / dataset / path
    target.parent.mkdir(parents=True, exist_ok=True)
    mirror = os.environ.get(MIRROR_ENV)
    downloader = _copy_from_mirror(Path(mirror) / dataset / path) if mirror else None
    try:
        local = pooch.retrieve(
            entry.url,
            known_hash=f"sha256:{entry.sha256}",
            fname=target.name,
            path=target.parent,
            downloader=downloader,
            progressbar=False,
        )
    except ValueError as err:
        got = re.search(r"but got ([0-9a-fA-F]+)", str(err))
        raise DataError(
            f"{dataset}/{path}: checksum mismatch, the file is truncated or altered. "
            f"Expected sha256 {entry.sha256}, got {got.group(1) if got else 'unknown'}. "
            f"Source: {entry.url}. Nothing was kept in the cache."
        ) from None
    except OSError as err:  # requests' connection errors are OSErrors too
        raise DataError(
            f"{dataset}/{path}: could not download {entry.url} ({err.__class__.__name__}). "
            f"Without network, point {MIRROR_ENV} at a local copy laid out as <mirror>/{dataset}/{path}."
        ) from None
    return Path(local)


@dataclasses.dataclass(frozen=True)
class Zhang1998:
    """Zhang's 1998 calibration data (five views of a planar pattern of 64 squares).

    Attributes
    ----------
    model : (256, 2) float array
        Corners of the model plane in inches (Z = 0), square by square, each square's
        corners in the order (0, -0.5), (0.5, -0.5), (0.5, 0), (0, 0) relative to it.
    observed : (5, 256, 2) float array
        The same corners detected in images 1..5, in pixels (u right, v down).
    images : (5, 480, 640) uint8 array or None
        The five images as grey levels (None when loaded with ``images=False``).
    published : dict
        Zhang's own result: ``alpha, gamma, beta, u0, v0, k1, k2`` (floats),
        ``rotations`` (5, 3, 3) and ``translations`` (5, 3) in inches (world to camera).
    citation : str
    """

    model: np.ndarray
    observed: np.ndarray
    images: np.ndarray | None
    published: dict
    citation: str


def _read_corners(path: Path) -> np.ndarray:
    return np.loadtxt(path, dtype=float).reshape(-1, 2)


def _read_published(path: Path) -> dict:
    numbers = [float(x) for x in path.read_text().split()]
    alpha, gamma, beta, u0, v0, k1, k2 = numbers[:7]
    views = np.array(numbers[7:]).reshape(5, 12)
    return {
        "alpha": alpha, "gamma": gamma, "beta": beta, "u0": u0, "v0": v0,
        "k1": k1, "k2": k2,
        "rotations": views[:, :9].reshape(5, 3, 3),
        "translations": views[:, 9:],
    }


def _read_grey_image(path: Path) -> np.ndarray:
    # Pillow comes with matplotlib and reads GIF on every platform (OpenCV builds may not).
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("L"), dtype=np.uint8)


def load_zhang1998(images: bool = True) -> Zhang1998:
    """Load Zhang's data through the registry (verified by checksum), as arrays.

    Cite Z. Zhang, "A flexible new technique for camera calibration", IEEE TPAMI 22(11),
    2000, wherever the data are used.
    """
    registry = read_registry()
    get = lambda name: fetch("zhang1998", name, registry)  # noqa: E731
    model = _read_corners(get("Model.txt"))
    observed = np.stack([_read_corners(get(f"data{i}.txt")) for i in range(1, 6)])
    published = _read_published(get("zhang-published-result.txt"))
    pictures = None
    if images:
        pictures = np.stack([_read_grey_image(get(f"images/CalibIm{i}.gif")) for i in range(1, 6)])
    citation = registry[("zhang1998", "Model.txt")].citation
    return Zhang1998(model, observed, pictures, published, citation)


OPENCV_LEFT_FRAMES = (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14)   # upstream has no left10


@dataclasses.dataclass(frozen=True)
class OpenCVLeft:
    """OpenCV's sample chessboard photos left01..left14 (13 photos, one camera, 640 x 480).

    Attributes
    ----------
    images : (13, 480, 640) uint8 array, grey levels, in the order of ``names``.
    names : tuple of str, the file names (``left01.jpg`` ...).
    inner : (9, 6), inner corners of the chessboard (columns, rows), as OpenCV's sample uses it.
    square : float, the square size in the sample's units (unknown physically: 1 unit).
    opencv : dict, what OpenCV's own sample calibration wrote (``left_intrinsics.yml``):
        ``camera_matrix`` (3, 3), ``distortion`` (5,), ``rms`` (float),
        ``per_view_rms`` (13,), ``flags`` (int; 2 is CALIB_FIX_ASPECT_RATIO).
    citation : str
    """

    images: np.ndarray
    names: tuple
    inner: tuple
    square: float
    opencv: dict
    citation: str


def _read_opencv_yml(path: Path) -> dict:
    import cv2

    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    try:
        return {
            "camera_matrix": fs.getNode("camera_matrix").mat(),
            "distortion": fs.getNode("distortion_coefficients").mat().ravel(),
            "rms": float(fs.getNode("avg_reprojection_error").real()),
            "per_view_rms": fs.getNode("per_view_reprojection_errors").mat().ravel().astype(float),
            "flags": int(fs.getNode("flags").real()),
        }
    finally:
        fs.release()


def load_opencv_left() -> OpenCVLeft:
    """Load OpenCV's sample chessboard photos through the registry (verified by checksum)."""
    registry = read_registry()
    names = tuple(f"left{i:02d}.jpg" for i in OPENCV_LEFT_FRAMES)
    images = np.stack([_read_grey_image(fetch("opencv_left", name, registry)) for name in names])
    opencv = _read_opencv_yml(fetch("opencv_left", "left_intrinsics.yml", registry))
    citation = registry[("opencv_left", "left01.jpg")].citation
    return OpenCVLeft(images, names, (9, 6), 1.0, opencv, citation)
