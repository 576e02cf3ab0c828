"""Safe file output for every command of the package: atomic writes, output folders the
program may replace, a lock for folders a study writes into, and strict JSON.

Rules (docs/input_checks.md):

* a file is written atomically: a temporary file beside it, flushed, then renamed over it
  (:func:`atomic_write_text`, :func:`atomic_path`), so a reader never sees half a file and a
  failure leaves the old one untouched;
* an output folder is only ever replaced when this program wrote it: it carries a manifest
  (:data:`MANIFEST`, listing the files written) and holds nothing else
  (:func:`check_output_folder`).  The current folder, its parents, the home folder, the root
  and an empty path are refused whatever they hold;
* a folder is replaced atomically (:func:`replace_folder`): the new content is written into
  a temporary sibling, then exchanged with the old folder in one rename (Linux
  ``renameat2(RENAME_EXCHANGE)``; two renames elsewhere), and only then are the old
  folder's listed files removed;
* a folder that a long run fills step by step (a study) is locked while it runs
  (:class:`FolderLock`); a lock left by a process that no longer exists is taken over.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import datetime as _dt
import json
import math
import os
import shutil
import socket
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from vpocket_crb.models.errors import FolderLockedError, OutputPathError

#: Name of the manifest file that marks a folder written by this program.
MANIFEST = ".vpocket-crb-output.json"
#: Name of the lock file of a folder a study is writing into.
LOCK_NAME = ".vpocket-crb.lock"
PROGRAM = "vpocket-crb"
#: Longest folder name accepted: 255 bytes (NAME_MAX of common file systems) less room for the
#: temporary sibling's ".<name>.new-XXXXXXXX".
MAX_NAME = 255 - 20
FILE_MODE = 0o644




# -- strict JSON ---------------------------------------------------------------------------------------
def strict_jsonable(obj: Any) -> Any:
    """A copy of ``obj`` that ``json.dumps(allow_nan=False)`` accepts: non-finite floats -> None,
    numpy scalars and arrays -> Python numbers and lists, tuples -> lists.

    Parameters
    ----------
    obj : Any
        Nested dicts, lists, tuples, numbers, strings, numpy values and paths.

    Returns
    -------
    Any
        The converted copy (dict keys as str, paths as str).

    Raises
    ------
    TypeError
        For any other type.
    """
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        np = None  # type: ignore[assignment]
    if isinstance(obj, bool) or obj is None or isinstance(obj, str | int):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): strict_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [strict_jsonable(v) for v in obj]
    if np is not None:
        if isinstance(obj, np.bool_):
            return bool(obj)
        if isinstance(obj, np.integer):
            return int(obj)
        if isinstance(obj, np.floating):
            return strict_jsonable(float(obj))
        if isinstance(obj, np.ndarray):
            return strict_jsonable(obj.tolist())
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def strict_json(obj: Any, indent: int | None = 2) -> str:
    """JSON text of ``obj`` with ``null`` for every NaN or infinity (never the non-JSON ``NaN``).

    Parameters
    ----------
    obj : Any
        As for ``strict_jsonable``.
    indent : int or None
        Indentation of ``json.dumps``.

    Returns
    -------
    str
        The JSON text.

    Raises
    ------
    TypeError
        For a value that cannot be converted.
    """
    return json.dumps(strict_jsonable(obj), indent=indent, allow_nan=False)


# -- atomic files ----------------------------------------------------------------------------------------
def _umask_mode(mode: int) -> int:
    umask = os.umask(0)
    os.umask(umask)
    return mode & ~umask


@contextlib.contextmanager
def atomic_path(target: str | Path, mode: int = FILE_MODE) -> Iterator[Path]:
    """Yield a temporary path beside ``target`` for a writer that needs a file name (figures,
    animations, ``numpy.savez``); on success it is renamed over ``target``, on failure removed.
    The name keeps ``target``'s suffix, so writers choosing a format by suffix work.

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).
    mode : int
        Permission bits of the file (less the umask).

    Yields
    ------
    Path
        The temporary path to write.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}", dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, _umask_mode(mode))
        os.replace(tmp, target)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def atomic_write_bytes(path: str | Path, data: bytes, mode: int = FILE_MODE) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file beside it, fsync, ``os.replace``).
    On any failure the temporary file is removed and an existing ``path`` is left untouched.

    Parameters
    ----------
    path : str or Path
        The file.
    data : bytes
        Its content.
    mode : int
        Permission bits (less the umask).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    with atomic_path(path, mode) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    return path


def atomic_write_text(path: str | Path, text: str, mode: int = FILE_MODE) -> Path:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` atomically; see :func:`atomic_write_bytes`.

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its content.
    mode : int
        Permission bits (less the umask).

    Returns
    -------
    Path
        ``path``.
    """
    return atomic_write_bytes(path, text.encode("utf-8"), mode)


def update_generated_pages(pages: Mapping[Path, str], check: bool, script: str) -> int:
    """Write or check pages generated from committed data (``scripts/*_tables.py``, ``scripts/cost_doc.py``).

    Parameters
    ----------
    pages : mapping of Path to str
        Each page and the text it should hold.
    check : bool
        Only compare: name every page whose file is missing or differs, on stderr.
    script : str
        The script that regenerates them, for the messages (``scripts/cost_doc.py``).

    Returns
    -------
    int
        The exit code: 1 when ``check`` finds a page out of date, else 0. Without ``check`` every page
        that differs is written atomically and named on stdout; the others are not touched.
    """
    stale = [p for p, text in pages.items() if not p.is_file() or p.read_text(encoding="utf-8") != text]
    if check:
        for p in stale:
            print(f"{Path(script).name}: {p} is not what its data give: run {script}", file=sys.stderr)
        return 1 if stale else 0
    for p in stale:
        atomic_write_text(p, pages[p])
        print(f"written {p}")
    return 0


# -- output folders --------------------------------------------------------------------------------------
def read_manifest(folder: str | Path) -> dict[str, Any] | None:
    """The manifest of ``folder`` when it is a valid one of this program, else None.

    Parameters
    ----------
    folder : str or Path
        A folder.

    Returns
    -------
    dict of str to Any or None
        The manifest (``program``, ``version``, ``kind``, ``written_utc``, ``files``, ...).
    """
    p = Path(folder) / MANIFEST
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("program") != PROGRAM or not isinstance(doc.get("files"), list):
        return None
    return doc


def _files_under(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if not p.is_dir())


def write_manifest(folder: str | Path, kind: str, extra: dict[str, Any] | None = None) -> Path:
    """Write the manifest of ``folder`` listing every file now in it (the manifest itself excluded).

    Parameters
    ----------
    folder : str or Path
        The folder.
    kind : str
        The kind of output (e.g. ``"case"``, ``"study"``).
    extra : dict of str to Any, optional
        Further entries of the manifest.

    Returns
    -------
    Path
        The manifest file.
    """
    from vpocket_crb import __version__

    folder = Path(folder)
    doc = {"program": PROGRAM, "version": __version__, "kind": kind,
           "written_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
           "files": [f for f in _files_under(folder) if f not in (MANIFEST, LOCK_NAME)], **(extra or {})}
    return atomic_write_text(folder / MANIFEST, strict_json(doc) + "\n")


def add_to_manifest(folder: str | Path, files: list[str | Path]) -> bool:
    """List ``files`` (paths inside ``folder``) in its manifest, if it has one (e.g. an animation
    written into a case output), so that they count as this program's output.  True if listed.

    Parameters
    ----------
    folder : str or Path
        The folder with the manifest.
    files : list of str or Path
        Files inside ``folder``.

    Returns
    -------
    bool
        Whether the folder has a manifest (and the files were listed).

    Raises
    ------
    ValueError
        If a file lies outside ``folder``.
    """
    folder = Path(folder)
    man = read_manifest(folder)
    if man is None:
        return False
    names = {str(Path(f).resolve().relative_to(folder.resolve())) for f in files}
    man["files"] = sorted(set(man["files"]) | names)
    atomic_write_text(folder / MANIFEST, strict_json(man) + "\n")
    return True


def _protected(resolved: Path) -> str | None:
    """Why ``resolved`` may never be an output folder (None when it may)."""
    if resolved == Path(resolved.anchor):
        return "it is the root folder"
    home = Path.home().resolve()
    if resolved == home:
        return "it is the home folder"
    cwd = Path.cwd().resolve()
    if resolved == cwd:
        return "it is the current folder"
    if resolved in cwd.parents:
        return "it is a parent of the current folder"
    if resolved in home.parents:
        return "it is a parent of the home folder"
    return None


def check_output_folder(path: str | Path | None, option: str = "--out", kind: str = "case",
                        replace: bool = True) -> Path:
    """Check that ``path`` may receive this program's output and return it, absolute.

    Refused (:class:`OutputPathError`, the message names ``option``): an empty path; the root,
    home and current folders and the parents of the latter two; a path that is, or lies
    under, an existing file; a symbolic link; an existing non-empty folder without this
    program's manifest, with a manifest of another ``kind``, or (``replace``: it will be
    replaced as a whole) holding files its manifest does not list; a place that cannot be
    written.  Nothing is created.

    Parameters
    ----------
    path : str or Path or None
        The output folder given.
    option : str
        The command-line option the messages name.
    kind : str
        The kind of output the folder must hold if it is an earlier output.
    replace : bool
        The folder will be replaced as a whole.

    Returns
    -------
    Path
        The folder, absolute and resolved.

    Raises
    ------
    OutputPathError
        As listed above.
    """
    text = "" if path is None else str(path)
    if not text.strip():
        raise OutputPathError(f"{option} is empty (an unset shell variable?): give an output folder")
    p = Path(os.path.expanduser(text))
    resolved = p.resolve()
    why = _protected(resolved)
    if why is not None:
        raise OutputPathError(f"{option} {text}: refused, {why}; give a new or an earlier output folder")
    too_long = [c for c in resolved.parts if len(os.fsencode(c)) > MAX_NAME]
    if too_long:
        raise OutputPathError(f"{option}: the folder name {too_long[0][:40]}... is longer than {MAX_NAME} bytes")
    if p.is_symlink():
        raise OutputPathError(f"{option} {text} is a symbolic link; give the folder itself")
    ancestor = resolved
    while not ancestor.exists():
        ancestor = ancestor.parent
    if ancestor != resolved and not ancestor.is_dir():
        raise OutputPathError(f"{option} {text}: {ancestor} is a file, not a folder")
    if resolved.exists():
        if not resolved.is_dir():
            raise OutputPathError(f"{option} {text} exists and is a file, not a folder")
        try:
            content = [c.name for c in resolved.iterdir() if c.name != LOCK_NAME]  # a lock: FolderLock decides
        except OSError as exc:
            raise OutputPathError(f"{option} {text}: cannot read the folder ({exc.strerror})") from None
        if content:
            man = read_manifest(resolved)
            if man is None:
                raise OutputPathError(
                    f"{option} {text} holds files this program did not write ({len(content)} entries, e.g. "
                    f"{sorted(content)[0]!r}); it is never replaced: give a new folder")
            if man.get("kind") != kind:
                raise OutputPathError(f"{option} {text} is the output of a {man.get('kind')!r} run, not of a "
                                      f"{kind!r} run; give another folder")
            if replace:
                listed = set(man["files"]) | {MANIFEST, LOCK_NAME}
                foreign = [f for f in _files_under(resolved) if f not in listed]
                if foreign:
                    raise OutputPathError(
                        f"{option} {text} is an earlier output but now also holds files it did not write "
                        f"({foreign[0]!r}{' ...' if len(foreign) > 1 else ''}); it is not replaced: move "
                        "those files or give a new folder")
        writable_dir = resolved.parent if replace else resolved
    else:
        writable_dir = ancestor
    try:  # a real probe: permission bits say nothing for root or on a read-only mount
        os.rmdir(tempfile.mkdtemp(prefix=".vpocket-crb-probe-", dir=writable_dir))
    except OSError as exc:
        raise OutputPathError(f"{option} {text}: cannot write in {writable_dir} ({exc.strerror or exc})") from None
    return resolved


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths atomically (Linux renameat2 RENAME_EXCHANGE); False when unsupported."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    rc = fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    return rc == 0


def remove_own_output(folder: str | Path) -> list[str]:
    """Delete the files ``folder``'s manifest lists (and the manifest), then the folders left empty.
    Anything not listed stays; returns what stayed.

    Parameters
    ----------
    folder : str or Path
        An output folder.

    Returns
    -------
    list of str
        Paths, relative to ``folder``, of the files that stayed (all of them without a manifest).
    """
    folder = Path(folder)
    man = read_manifest(folder)
    if man is None:
        return _files_under(folder) if folder.exists() else []
    for rel in [*man["files"], MANIFEST]:
        f = folder / rel
        if folder.resolve() not in f.resolve().parents:  # a listed name that points outside: ignore it
            continue
        with contextlib.suppress(FileNotFoundError, IsADirectoryError):
            f.unlink()
    for d in sorted((p for p in folder.rglob("*") if p.is_dir()), key=lambda p: len(p.parts), reverse=True):
        with contextlib.suppress(OSError):
            d.rmdir()
    with contextlib.suppress(OSError):
        folder.rmdir()
    return _files_under(folder) if folder.exists() else []


def replace_folder(out: str | Path, fill: Callable[[Path], None], kind: str = "case", option: str = "--out",
                   extra: dict[str, Any] | None = None) -> Path:
    """Write a folder atomically: ``fill(tmp)`` writes into a new temporary sibling of ``out``, a
    manifest is added, and the sibling takes ``out``'s place (an earlier output of this program
    is swapped out in one rename, then its listed files are removed).  ``out`` is checked by
    :func:`check_output_folder` first; on any failure ``out`` is left as it was.

    Parameters
    ----------
    out : str or Path
        The output folder.
    fill : callable
        ``fill(tmp)`` writes the folder's files into ``tmp``.
    kind : str
        The kind of output (manifest).
    option : str
        The command-line option the messages name.
    extra : dict of str to Any, optional
        Further entries of the manifest.

    Returns
    -------
    Path
        The output folder, absolute.

    Raises
    ------
    OutputPathError
        If ``out`` may not receive the output (``check_output_folder``), before ``fill`` runs.
    """
    out = check_output_folder(out, option=option, kind=kind)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.new-", dir=out.parent))
    swapped = False
    try:
        fill(tmp)
        write_manifest(tmp, kind, extra)
        os.chmod(tmp, _umask_mode(0o777))
        if not out.exists():
            os.rename(tmp, out)
            return out
        check_output_folder(out, option=option, kind=kind)  # still ours, after the run
        if _exchange(tmp, out):
            old = tmp  # tmp now holds the earlier output
        else:
            old = tmp.with_name(tmp.name.replace(".new-", ".old-"))
            os.rename(out, old)
            try:
                os.rename(tmp, out)
            except BaseException:
                os.rename(old, out)
                raise
        swapped = True
    except BaseException:
        if not swapped:
            shutil.rmtree(tmp, ignore_errors=True)  # our own temporary folder, never the output
        raise
    remove_own_output(old)
    with contextlib.suppress(OSError):
        old.rmdir()  # an earlier empty folder, exchanged out
    return out


# -- lock ------------------------------------------------------------------------------------------------
def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class FolderLock:
    """An exclusive lock on a folder (a file created with O_EXCL holding pid, host and start time).

    ``with FolderLock(folder, option="--out"):`` raises :class:`FolderLockedError` while another live
    process holds it; a lock of a process that no longer exists on this host is taken over."""

    def __init__(self, folder: str | Path, option: str = "--out", path: str | Path | None = None) -> None:
        self.path = Path(folder) / LOCK_NAME if path is None else Path(path)
        self.folder = Path(folder)
        self.option = option
        self.token = f"{os.getpid()}@{socket.gethostname()}"
        self.held = False

    def acquire(self) -> None:
        """Take the lock (a stale lock of a process that no longer exists on this host is taken over).

        Raises
        ------
        FolderLockedError
            If another live process holds it.
        """
        self.path.parent.mkdir(parents=True, exist_ok=True)
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, FILE_MODE)
            except FileExistsError:
                info = self._read()
                pid, host = info.get("pid"), info.get("host")
                if host == socket.gethostname() and isinstance(pid, int) and not _pid_alive(pid):
                    with contextlib.suppress(FileNotFoundError):
                        self.path.unlink()  # stale: its process is gone
                    continue
                if not info:  # being written right now, or unreadable
                    import time
                    time.sleep(0.2)
                    if not self.path.exists():
                        continue
                    info = self._read()
                raise FolderLockedError(
                    f"{self.option} {self.folder} is in use by another run (process {info.get('pid', '?')} "
                    f"on {info.get('host', '?')}, since {info.get('since', '?')}); wait for it to end, or delete "
                    f"{self.path} if that process no longer runs") from None
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump({"pid": os.getpid(), "host": socket.gethostname(), "token": self.token,
                           "since": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")}, fh)
            self.held = True
            return
        raise FolderLockedError(f"{self.option} {self.folder}: could not take the lock {self.path}")

    def _read(self) -> dict[str, Any]:
        try:
            doc = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return {}
        return doc if isinstance(doc, dict) else {}

    def release(self) -> None:
        """Release the lock if this object holds it (a lock file of another holder is left alone).
        """
        if self.held and self._read().get("token") == self.token:
            with contextlib.suppress(FileNotFoundError):
                self.path.unlink()
        self.held = False

    def __enter__(self) -> FolderLock:
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def output_lock(target: str | Path, option: str = "--out") -> FolderLock:
    """The lock of an output (a folder replaced as a whole, or a single file): a lock file beside it,
    ``.<name>.vpocket-crb.lock``, so that it survives the folder's atomic exchange.  Two runs into one
    output cannot both succeed: the second is refused (:class:`FolderLockedError`) while the first runs.

    Parameters
    ----------
    target : str or Path
        The output folder or file.
    option : str
        The command-line option the messages name.

    Returns
    -------
    FolderLock
        The lock, not yet taken.
    """
    target = Path(target)
    return FolderLock(target, option=option, path=target.parent / f".{target.name}{LOCK_NAME}")


# -- single output files ---------------------------------------------------------------------------------
def manifest_listing(path: str | Path) -> Path | None:
    """The folder whose manifest lists ``path`` (the nearest enclosing folder with a valid manifest), or
    None when no manifest lists it.

    Parameters
    ----------
    path : str or Path
        A file.

    Returns
    -------
    Path or None
        The folder, or None.
    """
    p = Path(path).resolve()
    for folder in p.parents:
        man = read_manifest(folder)
        if man is not None:
            rel = str(p.relative_to(folder))
            return folder if rel in man["files"] else None
    return None


def check_output_file(path: str | Path | None, option: str) -> Path:
    """Check that ``path`` may receive a file of this program and return it, absolute.

    A new file may be written wherever the folder can be written; an existing one only when a manifest
    of this program lists it (an earlier output, e.g. an animation added to a case folder).  Refused
    (:class:`OutputPathError` naming ``option``): an empty path, a folder, a symbolic link, a path under a
    file, a file no manifest lists, a place that cannot be written.  Nothing is created.

    Parameters
    ----------
    path : str or Path or None
        The output file given.
    option : str
        The command-line option the messages name.

    Returns
    -------
    Path
        The file, absolute and resolved.

    Raises
    ------
    OutputPathError
        As listed above.
    """
    text = "" if path is None else str(path)
    if not text.strip():
        raise OutputPathError(f"{option} is empty (an unset shell variable?): give an output file")
    p = Path(os.path.expanduser(text))
    if p.is_symlink():
        raise OutputPathError(f"{option} {text} is a symbolic link; give the file itself")
    resolved = p.resolve()
    if resolved.is_dir():
        raise OutputPathError(f"{option} {text} is a folder, not a file")
    ancestor = resolved.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputPathError(f"{option} {text}: {ancestor} is a file, not a folder")
    if resolved.exists() and manifest_listing(resolved) is None:
        raise OutputPathError(f"{option} {text} exists and this program did not write it (no output manifest "
                              "lists it); it is never overwritten: delete it or give a new name")
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".vpocket-crb-probe-", dir=ancestor))
    except OSError as exc:
        raise OutputPathError(f"{option} {text}: cannot write in {ancestor} ({exc.strerror or exc})") from None
    return resolved


def check_own_files(folder: str | Path, names: list[str], option: str = "--out") -> None:
    """Refuse (:class:`OutputPathError`) when a file ``folder / name`` exists that no manifest lists.

    Parameters
    ----------
    folder : str or Path
        The folder.
    names : list of str
        File names inside it.
    option : str
        The command-line option the messages name.

    Raises
    ------
    OutputPathError
        If such a file exists.
    """
    for name in names:
        f = Path(folder) / name
        if f.exists() and manifest_listing(f) is None:
            raise OutputPathError(f"{option} {folder}: {name} exists and this program did not write it (no output "
                                  "manifest lists it); it is never overwritten: move it or give another folder")


def record_own_files(folder: str | Path, files: list[str | Path], kind: str) -> None:
    """List ``files`` (written into ``folder`` by this program) in the manifest that covers ``folder``; where
    none does, start one in ``folder`` that lists only these files (never the folder's other files), so
    that a later run may replace them and nothing else.

    Parameters
    ----------
    folder : str or Path
        The folder the files were written into.
    files : list of str or Path
        The files, inside ``folder``.
    kind : str
        The kind of output a new manifest names (e.g. ``"figures"``).
    """
    folder = Path(folder)
    for parent in (folder, *folder.resolve().parents):
        if read_manifest(parent) is not None:
            add_to_manifest(parent, list(files))
            return
    from vpocket_crb import __version__

    names = sorted(str(Path(f).resolve().relative_to(folder.resolve())) for f in files)
    doc = {"program": PROGRAM, "version": __version__, "kind": kind,
           "written_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"), "files": names}
    atomic_write_text(folder / MANIFEST, strict_json(doc) + "\n")


def list_in_manifest(files: list[str | Path]) -> None:
    """Add each of ``files`` to the manifest of the nearest enclosing folder that has one (if any).

    Parameters
    ----------
    files : list of str or Path
        Files written by this program.
    """
    for f in files:
        p = Path(f).resolve()
        for folder in p.parents:
            if read_manifest(folder) is not None:
                add_to_manifest(folder, [p])
                break
