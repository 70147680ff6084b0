"""Run folders: atomic files, a manifest naming the run, and records of completed chunks.

A command that writes into ``--out`` opens the folder as a :class:`RunFolder`:

- every file lands atomically (:func:`atomic_path`: written under a temporary name in the same
  folder, flushed to disk, then renamed over the final name), so a file is either whole or
  absent, never half written;
- ``.springleg/run.json`` identifies the run (command, normalised arguments, content hash of
  the config and other input files, springleg version) and says whether it has finished; while
  it has not, the folder also holds an ``UNFINISHED`` file that says so;
- completed units of work (a row of a stability map, a point of a branch, a step of the study)
  are recorded in ``.springleg/chunks/``, one file per chunk, each written atomically;
- rerunning the same command over an unfinished folder resumes from its chunks; over a
  finished one it does not redo the work; over a folder of a different run it refuses with a
  one-line error, unless ``force`` is given, when the folder's contents are replaced whole
  (the old files are removed before any new one is written); with ``force`` the same run
  starts over; a folder that holds files but no run is refused even with ``force`` (it may
  hold the user's own files);
- a run that fails before it records a chunk leaves no folder that it created.

Layout of a run folder::

    OUT/
      <the command's files>      written at the end, each atomically
      UNFINISHED                 present until the run completes
      .springleg/run.json        the manifest: {"run": identity, "status": ...}
      .springleg/chunks/NAME     one record per completed chunk (removed at completion)
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import pickle
import shutil
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from springleg import __version__
from springleg.errors import SpringlegError

META = ".springleg"
MANIFEST = "run.json"
CHUNKS = "chunks"
MARKER = "UNFINISHED"
_TMP = ".tmp-"  # infix of temporary names: '.NAME.tmp-XXXX.EXT'


# ---------------------------------------------------------------- atomic files
def _fsync_dir(folder: Path) -> None:
    # the rename is durable only once the folder's entry is on disk (not on every platform)
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path next to ``path``; on success it is flushed and renamed to ``path``.

    The temporary name keeps the extension (writers such as matplotlib read the format from
    it).  If the body raises, the temporary file is removed and ``path`` is left as it was.

    Examples
    --------
    >>> with atomic_path(folder / "map.nc") as tmp:  # doctest: +SKIP
    ...     dataset.to_netcdf(tmp)
    """
    p = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{p.stem}{_TMP}", suffix=p.suffix, dir=p.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the mode open() would
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    _fsync_dir(p.parent)


def _umask() -> int:
    mask = os.umask(0)  # the only way to read it is to set it
    os.umask(mask)
    return mask


_UMASK = _umask()


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return write_bytes(path, text.encode("utf-8"))


# ---------------------------------------------------------------- the --out path
def check_out(path: str | Path | None) -> Path:
    """Refuse an output folder that cannot be used, before any work starts.

    Raises
    ------
    SpringlegError
        For an empty name, a path that is a file or lies under a file, or a folder (or the
        existing folder it would be created in) that cannot be written.
    """
    if path is None or str(path).strip() == "":
        raise SpringlegError("--out is empty: give a folder name")
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise SpringlegError(f"--out {p}: is a file, not a folder; give a folder name")
    probe = p
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise SpringlegError(f"--out {p}: {probe} is a file, so no folder can be made there")
    # os.access answers yes to root everywhere: try a real file
    try:
        fd, name = tempfile.mkstemp(prefix=".springleg-probe-", dir=probe)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        what = "folder" if probe == p else f"folder {probe} (where it would be made)"
        raise SpringlegError(
            f"--out {p}: cannot write into the {what}: {exc.strerror or exc}"
        ) from None
    return p


# ---------------------------------------------------------------- identity
def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's bytes (a config is identified by its content, not its name)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "unreadable"


def _normal(value: Any) -> Any:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    if isinstance(value, (list, tuple)):
        return [_normal(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def run_identity(command: str, arguments: Mapping[str, Any], inputs: Mapping[str, Any]) -> dict:
    """What makes two runs the same: command, arguments (floats by repr, sorted), the content
    hash of each input file (by role, not path), and the springleg version."""
    return {
        "command": command,
        "arguments": {k: _normal(arguments[k]) for k in sorted(arguments)},
        "inputs": {k: file_digest(v) for k, v in sorted(inputs.items()) if v is not None},
        "version": __version__,
    }


def _difference(old: Mapping, new: Mapping) -> str:
    """What sets two runs apart, in a few words."""
    if old.get("command") != new.get("command"):
        return f"of '{old.get('command', '?')}'"
    a, b = old.get("arguments", {}), new.get("arguments", {})
    names = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    names += sorted(
        f"{k} file"
        for k in set(old.get("inputs", {})) | set(new.get("inputs", {}))
        if old.get("inputs", {}).get(k) != new.get("inputs", {}).get(k)
    )
    if old.get("version") != new.get("version"):
        names.append(f"springleg version ({old.get('version')})")
    what = ", ".join(n.replace("_", "-") for n in names[:4]) or "identity"
    return f"of '{new.get('command')}' with another {what}"


# ---------------------------------------------------------------- run folder
class RunFolder:
    """An output folder opened for one run (see the module docstring for the rules).

    Use :func:`open_run`; then :meth:`path` for final file names; :meth:`chunk_names`,
    :meth:`save_arrays` / :meth:`load_arrays` (or the ``_object`` pair) for the record of
    completed work; :meth:`complete` at the end, and :meth:`abandon` when the command fails.
    """

    def __init__(self, root: Path, identity: dict, *, created: list[Path], status: str):
        self.root = root
        self.identity = identity
        self.status = status  # "new", "resumed" or "complete"
        self._created = created  # folders this run made, deepest last

    # ---- names
    @property
    def meta(self) -> Path:
        return self.root / META

    @property
    def chunk_dir(self) -> Path:
        return self.meta / CHUNKS

    def path(self, name: str) -> Path:
        """The final path of output file ``name``."""
        return self.root / name

    @property
    def resumed(self) -> bool:
        return self.status == "resumed"

    @property
    def finished(self) -> bool:
        return self.status == "complete"

    # ---- chunks
    def chunk_names(self, prefix: str = "") -> list[str]:
        """Names of the recorded chunks starting with ``prefix``, sorted."""
        if not self.chunk_dir.is_dir():
            return []
        return sorted(
            p.name
            for p in self.chunk_dir.iterdir()
            if p.name.startswith(prefix) and _TMP not in p.name and not p.name.startswith(".")
        )

    def save_arrays(self, name: str, arrays: Mapping[str, np.ndarray]) -> None:
        """Record chunk ``name`` (``.npz`` appended) as exact binary arrays."""
        self.chunk_dir.mkdir(parents=True, exist_ok=True)
        with atomic_path(self.chunk_dir / f"{name}.npz") as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **{k: np.asarray(v) for k, v in arrays.items()})

    def load_arrays(self, name: str) -> dict[str, np.ndarray] | None:
        """The arrays of chunk ``name``, or None if it was not recorded (or is unreadable)."""
        p = self.chunk_dir / f"{name}.npz"
        try:
            with np.load(p, allow_pickle=False) as z:
                return {k: z[k] for k in z.files}
        except (OSError, ValueError, KeyError, EOFError):
            return None

    def save_object(self, name: str, value: Any) -> None:
        """Record chunk ``name`` (``.pickle`` appended): Python objects (results with their
        floats exact).  Read back only from a folder whose manifest names this run."""
        self.chunk_dir.mkdir(parents=True, exist_ok=True)
        write_bytes(self.chunk_dir / f"{name}.pickle", pickle.dumps(value, protocol=4))

    def load_object(self, name: str, default: Any = None) -> Any:
        p = self.chunk_dir / f"{name}.pickle"
        try:
            return pickle.loads(p.read_bytes())
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
            return default

    def has_object(self, name: str) -> bool:
        return (self.chunk_dir / f"{name}.pickle").is_file()

    # ---- end of the run
    def complete(self, result: Mapping[str, Any] | None = None) -> None:
        """Mark the run finished (its files are all written) and drop the chunk records."""
        _write_manifest(self.root, self.identity, "complete", result)
        with contextlib.suppress(OSError):
            (self.root / MARKER).unlink()
        shutil.rmtree(self.chunk_dir, ignore_errors=True)
        self.status = "complete"

    def result(self) -> dict:
        """What :meth:`complete` stored (for a rerun over a finished run)."""
        doc = _read_manifest(self.root) or {}
        return doc.get("result") or {}

    def abandon(self) -> None:
        """The command failed: remove what a new run made if it recorded no chunk.

        A folder that holds completed chunks stays (rerunning resumes from them), and so does
        a resumed or finished run's; otherwise the files this run wrote are removed, and the
        folder too, with its parents, if this run created them.
        """
        if self.status != "new" or self.chunk_names():
            return
        # a new run started from an empty folder: everything in it is this run's own
        with contextlib.suppress(OSError):
            _clear(self.root)
        shutil.rmtree(self.meta, ignore_errors=True)
        for folder in reversed(self._created):
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if empty


def _read_manifest(root: Path) -> dict | None:
    p = root / META / MANIFEST
    try:
        doc = json.loads(p.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError, UnicodeDecodeError):
        return {"run": {}, "status": "unreadable"}
    return doc if isinstance(doc, dict) else {"run": {}, "status": "unreadable"}


def _write_manifest(root: Path, identity: dict, status: str, result=None) -> None:
    (root / META).mkdir(exist_ok=True)
    doc = {"run": identity, "status": status}
    if result is not None:
        doc["result"] = result
    write_text(root / META / MANIFEST, json.dumps(doc, indent=1) + "\n")


def _clear(root: Path) -> None:
    """Remove everything in ``root`` except the manifest."""
    for entry in root.iterdir():
        if entry.name == META:
            for sub in entry.iterdir():
                if sub.name != MANIFEST:
                    _remove(sub)
        else:
            _remove(entry)


def _remove(p: Path) -> None:
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p)
    else:
        p.unlink()


def _start(root: Path, identity: dict) -> None:
    # the new manifest goes first, marked 'replacing': a run killed while the old files are
    # being removed is recognised by its rerun, which finishes the clearing
    _write_manifest(root, identity, "replacing")
    _clear(root)
    write_text(root / MARKER, "this run has not finished: rerun the same command to resume\n")
    _write_manifest(root, identity, "unfinished")


def _decide(root: Path, identity: dict, force: bool) -> str:
    """What opening ``root`` for ``identity`` does: ``start`` (a fresh run, after removing
    whatever is there), ``resume`` or ``finished``; or a one-line refusal."""
    if not root.exists():
        return "start"
    doc = _read_manifest(root)
    if doc is None:
        if any(root.iterdir()):
            # --force replaces runs, never files that no run wrote (--out . holds the config)
            raise SpringlegError(
                f"--out {root}: the folder holds files that are not a springleg run (an older "
                "springleg's output?); give a new or empty folder, or remove them"
            )
        return "start"
    same = doc.get("run") == identity
    status = doc.get("status")
    if same and status in ("unfinished", "complete") and not force:
        return "finished" if status == "complete" else "resume"
    if (same and status == "replacing") or force:
        return "start"
    state = "a finished" if status == "complete" else "an unfinished"
    raise SpringlegError(
        f"--out {root}: holds {state} run {_difference(doc.get('run') or {}, identity)}; "
        "give another folder, or --force to replace it"
    )


def check_run(out: str | Path | None, identity: dict, *, force: bool = False) -> Path:
    """Refuse, before any work and without touching anything, what :func:`open_run` would
    refuse; returns the folder's path."""
    root = check_out(out)
    _decide(root, identity, force)
    return root


def open_run(out: str | Path | None, identity: dict, *, force: bool = False) -> RunFolder:
    """Open ``out`` for the run ``identity`` (see the module docstring for the rules).

    ``force`` also starts this same run over, discarding its chunks and files.

    Returns
    -------
    RunFolder
        ``status`` is ``"new"`` (an empty or created folder, or one replaced with ``force``),
        ``"resumed"`` (an unfinished folder of this run: its chunks are kept) or
        ``"complete"`` (this run has already finished there; nothing needs redoing).

    Raises
    ------
    SpringlegError
        The path cannot be used (:func:`check_out`), or the folder holds a different run or
        files of no run, and ``force`` is not given.
    """
    root = check_out(out)
    action = _decide(root, identity, force)
    created: list[Path] = []
    if not root.exists():
        missing = []
        p = root
        while not p.exists():
            missing.append(p)
            p = p.parent
        try:
            root.mkdir(parents=True)
        except OSError as exc:
            raise SpringlegError(
                f"--out {root}: cannot create the folder: {exc.strerror or exc}"
            ) from None
        created = list(reversed(missing))
    if action == "start":
        _start(root, identity)
        return RunFolder(root, identity, created=created, status="new")
    for tmp in [*root.glob(f".*{_TMP}*"), *(root / META / CHUNKS).glob(f".*{_TMP}*")]:
        with contextlib.suppress(OSError):
            tmp.unlink()  # debris of a write that was killed
    if action == "finished":  # and of a completion that was killed
        with contextlib.suppress(OSError):
            (root / MARKER).unlink()
        shutil.rmtree(root / META / CHUNKS, ignore_errors=True)
        return RunFolder(root, identity, created=created, status="complete")
    return RunFolder(root, identity, created=created, status="resumed")


def put(path: str | Path, write: Callable[[Path], object]) -> Path:
    """Call ``write(tmp)`` on a temporary path and move the file to ``path`` atomically.

    Raises
    ------
    SpringlegError
        The file cannot be written (``path`` is a folder, the disc is full, no permission):
        one line naming ``path``; the temporary file is removed.
    """
    try:
        with atomic_path(path) as tmp:
            write(tmp)
    except OSError as exc:
        raise SpringlegError(
            f"cannot write {str(path)!r}: {exc.strerror or exc}; remove what is in its "
            "place or give another --out"
        ) from None
    return Path(path)


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w", **kw) -> Iterator[Any]:
    """``open()`` on a temporary file that replaces ``path`` atomically when closed cleanly."""
    with atomic_path(path) as tmp, open(tmp, mode, **kw) as fh:
        yield fh
