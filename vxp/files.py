"""Every output vxp writes goes through here: whole or not at all, with one error path.

* :func:`atomic_write` writes a file beside its target and renames it into place, so an
  interrupted or failed run leaves the previous file untouched;
* :func:`write_together` replaces several related files (results and their explanation) as
  one: all are written first, then a journal names the renames still to do, so a run killed
  between two renames is completed by the next vxp that writes there (:func:`recover`);
* a failure to write (a folder that is not writable, a directory in the way, a full disk, a
  path under ``/proc``) is one :class:`VxpError`: ``cannot write PATH: reason``;
* temporary files carry the writer's process id, so those of a killed run are removed by the
  next run that writes in the folder (:func:`clean_stale`).
"""

from __future__ import annotations

import errno
import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from vxp.errors import VxpError

#: suffix of vxp's temporary files (``.NAME.PID.RANDOM.tmp``) and of its journals
TMP = ".tmp"
JOURNAL = ".vxp-journal"


def cannot_write(path: str | os.PathLike, e: BaseException | str) -> VxpError:
    reason = e if isinstance(e, str) else (getattr(e, "strerror", None) or str(e))
    return VxpError(f"cannot write {path}: {reason}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(folder: Path) -> None:
    """Remove the temporary files that killed vxp runs left in ``folder``, and finish their
    journals. Best effort: a folder vxp cannot list is left as it is."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for name in names:
        if name.endswith(JOURNAL):
            recover(folder / name)
    for name in names:
        parts = name.split(".")
        # .NAME.PID.RANDOM.tmp (NAME may hold dots): the pid is the third part from the end
        if name.startswith(".") and name.endswith(TMP) and len(parts) >= 5 and parts[-3].isdigit():
            if not _alive(int(parts[-3])):
                p = folder / name
                try:
                    if p.is_dir() and not p.is_symlink():
                        for q in p.iterdir():
                            q.unlink()
                        p.rmdir()
                    else:
                        p.unlink()
                except OSError:
                    pass


def temp_path(path: Path, suffix: str = "") -> Path:
    """A fresh name beside ``path`` for its temporary (unique per process and call)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=TMP + suffix,
                               dir=path.parent)
    os.close(fd)
    return Path(tmp)


def _prepare(path: Path) -> None:
    up = path.parent
    while not up.exists() and up != up.parent:
        up = up.parent
    if up.exists() and not up.is_dir():
        raise cannot_write(path, f"{up} is a file, not a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise cannot_write(path, e) from None
    if path.is_dir():
        raise cannot_write(path, "a directory is in the way")
    clean_stale(path.parent)


def _mode_bits(tmp: Path) -> None:
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; results are ordinary files


@contextmanager
def _temp_file(path: Path, mode: str):
    """Open a temporary beside ``path``; yields (handle, temp path); the file is flushed to
    disk (a full disk shows here, not later) and left in place for the caller to rename."""
    _prepare(path)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=TMP,
                                    dir=path.parent)
    except OSError as e:
        raise cannot_write(path, e) from None
    tmp = Path(name)
    try:
        with os.fdopen(fd, mode, encoding=None if "b" in mode else "utf-8") as fh:
            yield fh, tmp
            fh.flush()
            os.fsync(fh.fileno())
        _mode_bits(tmp)
    except OSError as e:
        _unlink(tmp)
        raise cannot_write(path, e) from None
    except BaseException:
        _unlink(tmp)
        raise


def _unlink(p: Path) -> None:
    try:
        p.unlink()
    except OSError:
        pass


def _replace(tmp: Path, path: Path) -> None:
    try:
        os.replace(tmp, path)
    except OSError as e:
        _unlink(tmp)
        if e.errno in (errno.EISDIR, errno.ENOTEMPTY, errno.EEXIST):
            raise cannot_write(path, "a directory is in the way") from None
        raise cannot_write(path, e) from None


@contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "w"):
    """Write ``path`` through a temporary beside it, renamed into place on success."""
    path = Path(path)
    with _temp_file(path, mode) as (fh, tmp):
        yield fh
    _replace(tmp, path)


def write_bytes(path: str | os.PathLike, data: bytes) -> None:
    with atomic_write(path, "wb") as fh:
        fh.write(data)


def write_together(parts: dict[str | os.PathLike, str | bytes]) -> None:
    """Replace every file of ``parts`` (path -> content) or none: all are written to
    temporaries first; then a journal lists the renames, which are done, and the journal is
    removed. A run killed during the renames leaves the journal, and the next vxp that writes
    in that folder finishes them (:func:`recover`), so the files never stay mixed."""
    if not parts:
        return
    if len(parts) == 1:
        (p, data), = parts.items()
        with atomic_write(p, "wb" if isinstance(data, bytes) else "w") as fh:
            fh.write(data)
        return
    done: list[tuple[Path, Path]] = []
    try:
        for p, data in parts.items():
            p = Path(p)
            with _temp_file(p, "wb" if isinstance(data, bytes) else "w") as (fh, tmp):
                fh.write(data)
            done.append((tmp, p))
        first = done[0][1]
        journal = first.with_name(f".{first.name}.{os.getpid()}{JOURNAL}")
        with _temp_file(journal, "w") as (fh, jt):
            json.dump([[str(t), str(p)] for t, p in done], fh)
        _replace(jt, journal)
    except BaseException:
        for t, _ in done:
            _unlink(t)
        raise
    for t, p in done:
        _replace(t, p)
    _unlink(journal)


def recover(journal: Path) -> None:
    """Finish the renames of a journal a killed :func:`write_together` left (those whose
    temporary is still there), then remove it; a journal whose writer lives is left alone."""
    parts = journal.name.split(".")
    if len(parts) >= 3 and parts[-2].isdigit() and _alive(int(parts[-2])) \
            and int(parts[-2]) != os.getpid():
        return
    try:
        pairs = json.loads(journal.read_text(encoding="utf-8"))
        for tmp, path in pairs:
            if Path(tmp).exists():
                os.replace(tmp, path)
        journal.unlink()
    except (OSError, ValueError, TypeError):
        pass
