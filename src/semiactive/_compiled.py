"""Where compiled (numba) code is cached, keyed on everything it compiles.

numba's own cache checks only the source file of the function it caches, so a kernel that
inlines a law, a damper or a hydraulic function from another file could run stale machine code
after that file was edited. Every cache of this package therefore lives in a directory named
after a hash of the package source (every ``.py`` file except the studies, reports and
command line, which compile nothing and which nothing compiled imports; and the numba and
Python versions): an edit of any file compiled code can reach gives a new directory, so
nothing compiled before the edit is ever loaded. The newest ``KEEP`` directories are kept,
older ones removed.

The directory is ``$SEMIACTIVE_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/semiactive`` (default
``~/.cache/semiactive``), then ``numba-<hash>``. Generated kernels (``engine.build``) are
written there too.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import sys
from contextlib import contextmanager

import numba

PACKAGE_ROOT = pathlib.Path(__file__).resolve().parent


UNCOMPILED = ("studies", "report", "cli.py", "_output.py", "plotting.py")
"""Parts of the package outside the key: no compiled code lives or is imported there."""
KEEP = 4
"""Cache directories kept (the newest), for other checkouts or versions in use."""


def source_hash(root: pathlib.Path = PACKAGE_ROOT) -> str:
    """sha256 over the relative path and bytes of every ``.py`` file under ``root`` but the
    ``UNCOMPILED`` parts, and the numba and Python versions (hex, 16 characters)."""
    digest = hashlib.sha256()
    digest.update(f"numba {numba.__version__} python {sys.version}".encode())
    for path in sorted(root.rglob("*.py")):
        if path.relative_to(root).parts[0] in UNCOMPILED:
            continue
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_root() -> pathlib.Path:
    """The base directory of every semiactive cache."""
    explicit = os.environ.get("SEMIACTIVE_CACHE_DIR")
    if explicit:
        return pathlib.Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return pathlib.Path(base) / "semiactive"


CACHE_DIR = cache_root() / f"numba-{source_hash()}"
"""The cache directory of this exact package source."""


def _prune():
    """Remove all but the ``KEEP`` most recently modified cache directories."""
    import shutil

    directories = sorted(CACHE_DIR.parent.glob("numba-*"), key=lambda p: p.stat().st_mtime,
                         reverse=True)
    for old in directories[KEEP:]:
        shutil.rmtree(old, ignore_errors=True)


@contextmanager
def keyed_numba_cache(directory: pathlib.Path | None = None):
    """Make ``numba.njit(cache=True)`` decorations inside the block cache into ``directory``
    (default ``CACHE_DIR``; a worker process is given its parent's) (the user's own numba
    cache setting is restored afterwards)."""
    previous = numba.config.CACHE_DIR
    directory = CACHE_DIR if directory is None else pathlib.Path(directory)
    if not directory.exists():
        directory.mkdir(parents=True, exist_ok=True)
        _prune()
    numba.config.CACHE_DIR = str(directory)
    try:
        yield
    finally:
        numba.config.CACHE_DIR = previous
