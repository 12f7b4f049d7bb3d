"""Output folders of the command line: nothing is overwritten without being asked.

A command writes into a new or empty folder, or into one it wrote before. Each folder it
writes gets a manifest, ``MANIFEST`` (JSON: the command, the version and the files written;
``files`` is null while a run is under way or after one was interrupted). Into a folder with a
complete manifest, the files of the earlier run are removed before the new run writes; a folder
holding anything else, or the files of a run that did not finish (what it wrote is not known),
is refused: nothing is removed that a finished run did not list.

Light on purpose (no numpy, no numba): the command line checks its folder before any work.
"""

from __future__ import annotations

import json
import os
import pathlib
from typing import NamedTuple

from .exceptions import ParameterError

MANIFEST = ".semiactive-run.json"
"""Name of the manifest file in every folder the command line writes."""


class Claim(NamedTuple):
    """An output folder made ready for a run.

    folder : Path - the folder [-]
    replaced : bool - it held an earlier run (its manifest) [-]
    removed : tuple of str - names of the earlier run's files removed [-]
    """

    folder: pathlib.Path
    replaced: bool
    removed: tuple


def stale_files(where: str, folder: str, entries, manifest: dict | None) -> list[str]:
    """The names to remove from a folder before a run writes into it; raises ParameterError
    when the folder holds anything the command line did not write.

    where : str - the command and option naming the folder, for the message, e.g.
        "paper: `--out`" [-]
    folder : str - the folder as given, for the message [-]
    entries : iterable of str - names of everything in the folder [-]
    manifest : dict or None - its manifest (``read_manifest``), None when it has none [-]
    """
    others = sorted(name for name in entries if name not in (MANIFEST, MANIFEST + ".tmp"))
    fix = "give a new or empty folder, or remove the files yourself"
    if manifest is None:
        if others:
            raise ParameterError(
                f"{where}={folder!r} is a folder with other files in it (e.g. {others[0]!r}) "
                f"and no {MANIFEST} of an earlier semiactive run: nothing is overwritten "
                f"without being asked; {fix}")
        return []
    if manifest["files"] is None:
        if others:
            raise ParameterError(
                f"{where}={folder!r} holds the files of a semiactive run that did not finish "
                f"(e.g. {others[0]!r}); which of them it wrote is not known, so none is "
                f"removed: {fix}")
        return []
    foreign = [name for name in others if name not in manifest["files"]]
    if foreign:
        raise ParameterError(
            f"{where}={folder!r} holds {foreign[0]!r}, which the earlier semiactive run "
            f"there did not write (its {MANIFEST} lists what it wrote): move it away, or {fix}")
    return others


def read_manifest(where: str, folder: pathlib.Path) -> dict | None:
    """The manifest of ``folder`` (keys "command", "version", "files"), None when it has none;
    raises ParameterError for a file of that name that is not one."""
    path = folder / MANIFEST
    try:
        if not path.exists():
            return None
        manifest = json.loads(path.read_text())
        files = manifest["files"]
        if files is not None and not (isinstance(files, list)
                                      and all(isinstance(name, str) for name in files)):
            raise TypeError("`files` must be a list of file names or null")
    except (OSError, ValueError, TypeError, KeyError) as error:
        raise ParameterError(
            f"{where}={os.fspath(folder)!r} has a {MANIFEST} that is not a semiactive "
            f"manifest ({type(error).__name__}: {error}): give a new or empty folder, or "
            "remove its files yourself") from None
    return manifest


def check_folder_name(where: str, folder: str) -> pathlib.Path:
    """``folder`` as a Path; raises ParameterError (``where``: see ``stale_files``) when it
    is empty or an existing file."""
    if not str(folder).strip():
        raise ParameterError(f"{where}={folder!r} is empty: give the path of a folder, "
                             "e.g. results/paper")
    path = pathlib.Path(folder)
    try:
        is_file = path.exists() and not path.is_dir()
    except OSError as error:
        raise ParameterError(f"{where}={folder!r} cannot be used ({error.strerror}): give "
                             "a shorter path to a folder you can write to") from None
    if is_file:
        raise ParameterError(
            f"{where}={folder!r} is an existing file, not a folder: give the path of a new "
            f"or empty folder, e.g. {path.with_name(path.stem + '-results')}")
    return path


def check_folder(where: str, folder: str):
    """(folder as a Path, its manifest or None, the earlier run's files to remove) when
    ``folder`` can be claimed; raises ParameterError, changing nothing, when it is a file,
    cannot be read or holds files the command line did not write. A folder that does not
    exist yet can be claimed (manifest None, nothing to remove)."""
    path = check_folder_name(where, folder)
    if not path.is_dir():
        return path, None, []
    try:
        entries = [entry.name for entry in path.iterdir()]
    except OSError as error:
        raise ParameterError(f"{where}={folder!r} cannot be read ({error.strerror}): give a "
                             "folder you can write to") from None
    manifest = read_manifest(where, path)
    return path, manifest, stale_files(where, folder, entries, manifest)


def write_manifest(folder: pathlib.Path, command: list[str], version: str, files) -> None:
    """Write the manifest of ``folder`` atomically; ``files`` None marks a run under way."""
    temporary = folder / (MANIFEST + ".tmp")
    temporary.write_text(json.dumps({"command": command, "version": version,
                                     "files": files}, indent=2) + "\n")
    os.replace(temporary, folder / MANIFEST)


def claim(where: str, folder: str, command: list[str], version: str) -> Claim:
    """Make ``folder`` ready for a run: create it, check it holds nothing foreign, mark the run
    under way in its manifest, and remove the earlier run's files. Raises ParameterError, before
    anything is removed, for a folder that is a file, holds foreign files or is not writable.

    where : str - the command and option naming the folder, e.g. "paper: `--out`" [-]
    folder : str - the folder [-]
    command : list of str - the command line, recorded in the manifest [-]
    version : str - the package version, recorded in the manifest [-]
    """
    path = check_folder_name(where, folder)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ParameterError(f"{where}={folder!r} cannot be created ({error.strerror}): give "
                             "a folder in a place you can write to, e.g. under your home "
                             "folder") from None
    path, manifest, stale = check_folder(where, folder)
    try:
        write_manifest(path, command, version, None)
    except OSError as error:
        raise ParameterError(f"{where}={folder!r} is not writable ({error.strerror}): give "
                             "a folder you can write to, or change its permissions") from None
    for name in stale:
        try:
            (path / name).unlink()
        except OSError as error:
            raise ParameterError(f"{where}={folder!r}: cannot remove {name!r} of the earlier "
                                 f"run ({error.strerror}): remove it yourself") from None
    return Claim(path, manifest is not None, tuple(stale))


def record(folder: pathlib.Path, command: list[str], version: str) -> list[str]:
    """List the files a finished run wrote into ``folder`` (everything but the manifest, by
    ``claim``'s rule), write them into its manifest and return them, sorted."""
    written = sorted(entry.name for entry in folder.iterdir()
                     if entry.name not in (MANIFEST, MANIFEST + ".tmp"))
    write_manifest(folder, command, version, written)
    return written
