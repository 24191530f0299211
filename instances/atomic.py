"""Writing output files safely: the one way every truckdrone writer puts a file on disk.

Rules (``docs/cli.md`` §"Output files"):

* A new file, or an existing regular file, is written to a temporary file in
  the same folder and renamed over the path: a reader never sees, and an
  error or an interrupt never leaves, a partial file.
* A file that is replaced keeps its permission bits (and, where the process
  may set them, its owner and group); a new file gets the bits the umask
  gives.
* A symbolic link is kept: its target is written.
* A character device or a FIFO (``/dev/null``, a terminal, a named pipe) and
  the process's own streams (``/dev/stdout``, ``/dev/stderr``, ``/dev/fd/N``)
  are written through, never replaced.  A block device, a socket or a folder
  is refused with an :class:`OutputError`.
* Under :func:`output_policy`, a path that is one of the run's inputs (the
  same file, under any name, or an existing file inside an input folder) is
  refused, and with ``no_clobber`` an existing file is never replaced.

Appending writers (result logs that a resumed run extends) open their file
with ``open_output(path, append=True)``, which applies the same checks.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import stat
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Iterator

from truckdrone.energy.errors import InputError


class OutputError(InputError):
    """An output path that must not be written (an input of the run, a device, an existing file).

    Parameters
    ----------
    path : str or Path
        The output path as given.
    message : str
        Why it is refused.
    """

    def __init__(self, path, message: str):
        self.path = str(path)
        super().__init__(f"{path}: {message}")


@dataclass(frozen=True)
class OutputPolicy:
    """What the outputs of one run must respect.

    Attributes
    ----------
    inputs : tuple of str
        Real paths (symbolic links resolved) of the files and folders the run reads.
    no_clobber : bool
        Refuse to replace any existing file.
    written : set of str
        Real paths this run has written: it may write them again (a result
        file that grows, or one it rewrites) even inside an input folder or
        under ``no_clobber``.
    """

    inputs: tuple[str, ...] = ()
    no_clobber: bool = False
    written: set = field(default_factory=set)


_PENDING: set[str] = set()
"""Temporary files being written now (removed by :func:`remove_pending` before an abort)."""

_POLICY: contextvars.ContextVar[OutputPolicy] = contextvars.ContextVar("truckdrone_output_policy",
                                                                       default=OutputPolicy())


@contextlib.contextmanager
def output_policy(inputs=(), no_clobber: bool = False) -> Iterator[OutputPolicy]:
    """Within the block, every writer refuses the ``inputs`` and, with ``no_clobber``, existing files.

    Parameters
    ----------
    inputs : iterable of str or Path
        Files and folders the run reads (None and empty names are skipped).
    no_clobber : bool
        Never replace an existing file.
    """
    policy = OutputPolicy(tuple(os.path.realpath(p) for p in inputs if p is not None and str(p) != ""),
                          bool(no_clobber))
    token = _POLICY.set(policy)
    try:
        yield policy
    finally:
        _POLICY.reset(token)


@dataclass(frozen=True)
class _Target:
    kind: str  # "through" (device, FIFO, own stream), "replace" (existing regular file) or "create"
    path: Path  # the file to write: the symbolic link's target for "replace" and "create"
    mode: int | None  # permission bits of the replaced file
    owner: tuple[int, int] | None  # (uid, gid) of the replaced file


def _own_descriptor(path: Path) -> int | None:
    """N when ``path`` names descriptor N of this process (``/dev/stdout``, ``/dev/fd/N``, ``/proc/self/fd/N``)."""
    p = os.path.abspath(path)
    own = ("/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/", f"/proc/{os.getpid()}/fd/")
    for _ in range(40):
        for prefix in own:
            rest = p[len(prefix):] if p.startswith(prefix) else ""
            if rest.isdigit():
                return int(rest)
        if not os.path.islink(p):
            return None
        p = os.path.normpath(os.path.join(os.path.dirname(p), os.readlink(p)))
    return None


def _target(path) -> _Target:
    """Where and how ``path`` is written under the current policy; :class:`OutputError` if it must not be."""
    given = Path(path)
    if str(path) == "":
        raise OutputError(path, "empty output path")
    policy = _POLICY.get()
    if _own_descriptor(given) is not None:
        return _Target("through", given, None, None)
    real = Path(os.path.realpath(given))
    try:
        st = os.stat(real)
    except FileNotFoundError:
        st = None
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise OutputError(path, "is a folder, not a file")
        if stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode):
            return _Target("through", given, None, None)
        if not stat.S_ISREG(st.st_mode):
            raise OutputError(path, "is a block device or socket; refusing to write to it")
    elif not real.parent.is_dir():
        raise OutputError(path, f"folder {real.parent} does not exist")
    own = str(real) in policy.written
    for inp in policy.inputs:
        same = st is not None and os.path.exists(inp) and os.path.samestat(st, os.stat(inp))
        inside = (st is not None and not own and os.path.isdir(inp)
                  and str(real).startswith(inp.rstrip(os.sep) + os.sep))
        if same or inside:
            raise OutputError(path, "is an input of this run; refusing to overwrite it")
    if st is None:
        return _Target("create", real, None, None)
    if policy.no_clobber and not own:
        raise OutputError(path, "exists; not replaced (no-clobber)")
    return _Target("replace", real, stat.S_IMODE(st.st_mode), (st.st_uid, st.st_gid))


def _remember(path: Path) -> None:
    """Note that this run wrote ``path`` (only under a policy that restricts anything)."""
    policy = _POLICY.get()
    if policy.inputs or policy.no_clobber:
        policy.written.add(str(path))


def remove_pending() -> None:
    """Remove the temporary files of writes still in progress (for a process about to end abruptly)."""
    for tmp in list(_PENDING):
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def check_output(path) -> None:
    """Raise :class:`OutputError` now if ``path`` could not be written later (check before long work)."""
    _target(path)


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def open_output(path, binary: bool = False, newline: str | None = None, append: bool = False) -> Iterator[IO]:
    """Open ``path`` for writing by the rules of this module; the file appears when the block ends.

    Parameters
    ----------
    path : str or Path
        The output file.
    binary : bool
        Yield a binary file (``bytes``); else text in UTF-8.
    newline : str, optional
        As for :func:`open` (``""`` for CSV writers).
    append : bool
        Append to the file in place (created if missing) instead of replacing it.

    Yields
    ------
    file object
        Write to it; on an exception inside the block the temporary file is
        removed and ``path`` is untouched.
    """
    target = _target(path)
    text_args = {} if binary else {"encoding": "utf-8", "newline": newline}
    if target.kind == "through" or append:
        fd = _own_descriptor(target.path) if target.kind == "through" else None
        if fd is None:
            with open(target.path, ("a" if append else "w") + ("b" if binary else ""), **text_args) as fh:
                yield fh
            if target.kind != "through":
                _remember(target.path)
            return
        # one of this process's descriptors: write through a duplicate, at its offset, after what is buffered
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        with os.fdopen(os.dup(fd), "wb" if binary else "w", **text_args) as fh:
            yield fh
        return
    folder = target.path.parent
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{target.path.name}.", suffix=".tmp")
    except PermissionError:
        raise OutputError(path, f"cannot create a file in {folder}: permission denied") from None
    _PENDING.add(tmp)
    try:
        with os.fdopen(fd, "wb" if binary else "w", **text_args) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, target.mode if target.mode is not None else _new_file_mode())
        if target.owner is not None:
            with contextlib.suppress(PermissionError):
                os.chown(tmp, *target.owner)
        if target.kind == "create" and _POLICY.get().no_clobber:
            try:
                os.link(tmp, target.path)  # fails if the file appeared meanwhile
            except FileExistsError:
                raise OutputError(path, "exists; not replaced (no-clobber)") from None
            except OSError:  # a file system without hard links: check, then rename
                if os.path.lexists(target.path):
                    raise OutputError(path, "exists; not replaced (no-clobber)") from None
                os.replace(tmp, target.path)
            else:
                os.unlink(tmp)
        else:
            os.replace(tmp, target.path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        _PENDING.discard(tmp)
    _remember(target.path)


def write_text_atomic(path, text: str, newline: str | None = None) -> Path:
    """Write ``text`` to ``path`` by the rules of this module; returns ``path`` as given."""
    with open_output(path, newline=newline) as fh:
        fh.write(text)
    return Path(path)


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` by the rules of this module; returns ``path`` as given."""
    with open_output(path, binary=True) as fh:
        fh.write(data)
    return Path(path)
