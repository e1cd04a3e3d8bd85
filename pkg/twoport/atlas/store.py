"""The atlas on disk: a folder of chunks while it is computed, one deterministic ``.npz`` when done.

The chunk store
---------------
A folder (``<out>.parts/`` beside the final file) holding ``spec.json``
(the parameters, :meth:`AtlasSpec.to_json`, and their hash), a ``lock`` file
and one ``chunk_NNNNNN.npz`` per finished chunk.  Every file is written to a
temporary name in the same folder and moved into place with
:func:`os.replace` (atomic on POSIX and Windows), so a file that exists is
complete: an interrupted run loses at most the chunks in flight, and a
rerun with the same parameters computes only the chunks that are missing.

The store owns only what it made:

* a folder without ``spec.json``, with a ``spec.json`` that is not this library's, or holding
  any file that is not one of the names above (or their temporary files) is refused
  (:class:`StoreError`) and nothing in it is touched or deleted;
* a store (or a final file) made with *other* parameters is refused (:class:`StoreMismatch`);
* each chunk holds a SHA-256 ``checksum`` of its arrays and of the spec's hash, verified
  whenever the store is opened or read: an edited, truncated or empty chunk is refused, naming
  the file (deleting that chunk is safe: a rerun recomputes it);
* a run holds an exclusive lock (``flock`` on ``lock``, released by the OS if the process
  dies): a second run on the same ``out`` is refused at once (:class:`StoreBusy`);
* at the end only the files the store made are deleted, then the folder if it is empty.

Every error names the file and says whether deleting it is safe.

The final file
--------------
:func:`save_atlas` writes the arrays (shape ``spec.shape``, one per
:data:`~twoport.atlas.compute.FIELDS`), ``spec`` (the JSON) and ``hash``
into a ZIP archive in numpy's ``.npz`` layout, *stored* (not deflated) and
with a fixed timestamp: :func:`numpy.savez` stamps each member with the
current time (and zlib's output can change between zlib versions), so
``savez`` is not byte-stable; this writer is (same atlas, same bytes), and
:func:`numpy.load` reads it.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
import stat
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .compute import FIELDS
from .grid import AtlasSpec

__all__ = [
    "StoreError",
    "StoreBusy",
    "StoreMismatch",
    "Atlas",
    "ChunkStore",
    "parts_dir",
    "save_atlas",
    "load_atlas",
]

_EPOCH = (1980, 1, 1, 0, 0, 0)  # the earliest ZIP timestamp: a constant, not the time of writing


class StoreError(ValueError):
    """A file or folder on disk is not what the store expects; the message names it and says
    whether deleting it is safe.  Nothing was deleted."""


class StoreMismatch(StoreError):
    """A store or atlas file on disk holds an atlas of other parameters."""


class StoreBusy(StoreError):
    """Another run holds the store's lock (a run on the same ``out`` is in progress)."""


_SAFE = "deleting it is safe (a rerun recomputes it)"
_NOT_OURS = "it is not this atlas's: nothing was touched; move it away or choose another --out"


@dataclass(frozen=True)
class Atlas:
    """A computed atlas: its parameters and one array of shape ``spec.shape`` per field."""

    spec: AtlasSpec  # the parameters (and the axes: spec.values(name))
    data: dict  # {field: ndarray of shape spec.shape}, the fields of FIELDS

    def __getitem__(self, name):
        return self.data[name]

    @property
    def stable(self) -> np.ndarray:
        """True where even the least stable termination found is stable (radius < 1)."""
        return self.data["radius"] < 1.0

    def to_xarray(self):
        """The atlas as an ``xarray.Dataset``: one variable per field of
        :data:`~twoport.atlas.compute.FIELDS` plus ``stable``, dimensions named by the axes
        (``spec.names``) with their values as coordinates (``family``: its index into
        ``spec.families``), the parameters in ``attrs['spec']`` (JSON) and ``attrs['hash']``.

        Raises ImportError (one line naming the package) when xarray is not installed.
        """
        from .._optional import require

        xr = require("xarray", "Atlas.to_xarray")  # not in an extra: pip install xarray
        dims = self.spec.names
        coords = {n: np.asarray(self.spec.values(n)) for n in dims}
        variables = {f: (dims, np.asarray(self.data[f])) for f in FIELDS}
        variables["stable"] = (dims, self.stable)
        return xr.Dataset(
            variables,
            coords=coords,
            attrs={"spec": self.spec.to_json(), "hash": self.spec.hash},
        )


def _atomic_write(path: Path, data: bytes):
    try:
        _atomic_write_raw(path, data)
    except OSError as e:
        raise StoreError(
            f"cannot write {str(path)!r}: {e.strerror or e}; nothing on disk was deleted"
        ) from None


def _atomic_write_raw(path: Path, data: bytes):
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o644)  # mkstemp's 0o600 is for secrets; an atlas is for reading
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _npz_bytes(arrays: dict) -> bytes:
    """``arrays`` as an ``.npz`` archive, byte-stable (stored members, fixed timestamps)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as z:
        for name in sorted(arrays):
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=_EPOCH)
            info.external_attr = 0o644 << 16
            z.writestr(info, member.getvalue())
    return buf.getvalue()


def _read_npz(path, safe: str = "") -> dict:
    """The arrays of the ``.npz`` file ``path``; StoreError naming it if it is not one (``safe``:
    what to tell about deleting it)."""
    path = Path(path)
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            raise StoreError(f"{str(path)!r} is not a regular file")
        with np.load(path, allow_pickle=False) as f:
            return {k: f[k] for k in f.files}
    except StoreError as e:
        raise StoreError(f"{e}; {safe}" if safe else str(e)) from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
        why = getattr(e, "strerror", None) or str(e).splitlines()[0] or type(e).__name__
        raise StoreError(
            f"{str(path)!r} is not a readable atlas file ({why})" + (f"; {safe}" if safe else "")
        ) from None


def _checksum(spec_hash: str, arrays: dict) -> str:
    """SHA-256 of the spec's hash and of each field's dtype, shape and bytes (FIELDS order)."""
    h = hashlib.sha256(spec_hash.encode())
    for name in FIELDS:
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}:".encode())
        h.update(a.tobytes())
    return h.hexdigest()


_CHUNK = re.compile(r"chunk_([0-9]{6})\.npz")
_TMP = re.compile(r"(?:chunk_[0-9]{6}\.npz|spec\.json)\..+\.tmp")


def parts_dir(out) -> Path:
    """The chunk store of the final file ``out``: the folder ``<out>.parts`` beside it."""
    out = Path(out)
    return out.with_name(out.name + ".parts")


class ChunkStore:
    """The folder of finished chunks of one atlas (see the module docstring).

    Opening creates the folder, its ``lock`` and its ``spec.json``, or checks that an existing
    folder is a store of the same parameters that holds only its own files (else
    :class:`StoreMismatch` or :class:`StoreError`, nothing touched).  ``lock=True`` takes the
    exclusive lock (:class:`StoreBusy` if another run holds it); release it with
    :meth:`close` (or use the store as a context manager).
    """

    def __init__(self, path, spec: AtlasSpec, lock: bool = False):
        self.path = Path(path)
        self.spec = spec
        self._lock_fd = None
        self.created = False  # True when this object made the folder
        meta = self.path / "spec.json"
        if os.path.lexists(self.path):
            if not self.path.is_dir():
                raise StoreError(
                    f"{str(self.path)!r} exists and is not a folder: it is not a chunk store; "
                    f"{_NOT_OURS}"
                )
            self._check_owned(meta)  # before the lock: nothing is created in a foreign folder
            if lock:
                self._lock()
        else:
            try:
                self.path.mkdir(parents=True)
            except FileExistsError:  # another run made it just now
                raise StoreBusy(
                    f"{str(self.path)!r} was just created by another run on the same output; "
                    "wait for it to finish (nothing was touched)"
                ) from None
            except OSError as e:
                raise StoreError(
                    f"cannot create the store folder {str(self.path)!r}: {e.strerror or e}"
                ) from None
            self.created = True
            if lock:
                self._lock()
            doc = {"hash": spec.hash, "spec": json.loads(spec.to_json())}
            _atomic_write(meta, (json.dumps(doc, sort_keys=True, indent=1) + "\n").encode())

    # ------------------------------------------------------------- ownership, the lock

    def _check_owned(self, meta):
        where = str(self.path)
        if not os.path.lexists(meta):
            raise StoreError(
                f"the folder {where!r} has no spec.json: it was not made by an atlas run (or its "
                f"spec was deleted), so its contents cannot be trusted; {_NOT_OURS}"
            )
        try:
            if not meta.is_file():
                raise OSError(0, "not a regular file")
            held = json.loads(meta.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            why = getattr(e, "strerror", None) or str(e).splitlines()[0]
            raise StoreError(
                f"{str(meta)!r} is not a store's spec ({why}): the folder {where!r} cannot be "
                "trusted; if it is a store of yours, deleting the folder is safe (its chunks are "
                "recomputed), otherwise move it away"
            ) from None
        if not isinstance(held, dict) or not isinstance(held.get("hash"), str):
            raise StoreError(
                f"{str(meta)!r} is not a store's spec (a JSON object with a hash): the folder "
                f"{where!r} cannot be trusted; if it is a store of yours, deleting the folder is "
                "safe (its chunks are recomputed), otherwise move it away"
            )
        if held["hash"] != self.spec.hash:
            raise StoreMismatch(
                f"the store {where!r} holds an atlas of other parameters "
                f"(hash {held['hash'][:12]}, these are {self.spec.hash[:12]}): "
                "choose another output or delete it"
            )
        try:
            doc = json.dumps(held.get("spec"), sort_keys=True, separators=(",", ":"))
        except (TypeError, ValueError):
            doc = None
        if doc != self.spec.to_json():
            raise StoreError(
                f"{str(meta)!r}: its parameters do not match its hash (edited?); deleting the "
                "folder is safe (its chunks are recomputed)"
            )
        foreign = sorted(
            n for n in os.listdir(self.path) if not self._ours(n)
        )
        if foreign:
            raise StoreError(
                f"the store {where!r} holds files it did not make ({', '.join(foreign[:3])}"
                f"{', ...' if len(foreign) > 3 else ''}): {_NOT_OURS}"
            )

    def _ours(self, name):
        if name in ("spec.json", "lock") or _TMP.fullmatch(name):
            return True
        m = _CHUNK.fullmatch(name)
        return bool(m) and int(m.group(1)) < self.spec.n_chunks

    def _lock(self):
        path = self.path / "lock"
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as e:
            raise StoreError(
                f"cannot open the store's lock {str(path)!r}: {e.strerror or e} (is the folder "
                "writable?); nothing was deleted"
            ) from None
        try:
            import fcntl
        except ImportError:  # not POSIX: no lock (a second run would still find its chunks)
            self._lock_fd = fd
            return
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise StoreBusy(
                f"another run is computing this atlas (it holds {str(path)!r}): wait for it to "
                "finish or stop it; nothing was touched"
            ) from None
        self._lock_fd = fd

    def close(self):
        """Release the lock (if held)."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ------------------------------------------------------------------- chunks

    def _file(self, index: int) -> Path:
        return self.path / f"chunk_{index:06d}.npz"

    def done(self) -> set:
        """Indices of the finished chunks, each verified (:meth:`read`: checksum, shape)."""
        out = set()
        for i in range(self.spec.n_chunks):
            if os.path.lexists(self._file(i)):
                self.read(i)
                out.add(i)
        return out

    def write(self, index: int, arrays: dict):
        """Store chunk ``index`` (atomically), with its checksum."""
        n = len(self.spec.chunk_cells(index))
        if set(arrays) != set(FIELDS) or any(np.shape(a) != (n,) for a in arrays.values()):
            raise ValueError(f"chunk {index} must hold the fields {FIELDS}, each of length {n}")
        doc = dict(arrays)
        doc["checksum"] = np.array(_checksum(self.spec.hash, arrays))
        _atomic_write(self._file(index), _npz_bytes(doc))

    def read(self, index: int) -> dict:
        """The arrays of chunk ``index``, after checking its fields, shapes and checksum."""
        path = self._file(index)
        raw = _read_npz(path, _SAFE)
        n = len(self.spec.chunk_cells(index))
        if set(raw) != {*FIELDS, "checksum"} or any(raw[f].shape != (n,) for f in FIELDS):
            raise StoreError(
                f"{str(path)!r} is not chunk {index} of this atlas (fields or shapes differ); "
                f"{_SAFE}"
            )
        data = {f: raw[f] for f in FIELDS}
        if str(raw["checksum"]) != _checksum(self.spec.hash, data):
            raise StoreError(
                f"{str(path)!r}: its checksum does not match its contents and this atlas's "
                f"parameters (edited or damaged); {_SAFE}"
            )
        return data

    def assemble(self) -> Atlas:
        """The atlas from every chunk (all must be finished)."""
        missing = sorted(set(range(self.spec.n_chunks)) - self.done())
        if missing:
            raise ValueError(f"the store lacks {len(missing)} chunks, the first is {missing[0]}")
        parts = [self.read(i) for i in range(self.spec.n_chunks)]
        data = {f: np.concatenate([p[f] for p in parts]).reshape(self.spec.shape) for f in FIELDS}
        return Atlas(self.spec, data)

    def remove(self):
        """Delete the files the store made (after its atlas has been saved), then the folder if
        nothing else is in it; a file it did not make is left where it is."""
        names = os.listdir(self.path)
        for n in names:
            if self._ours(n) and n != "lock":
                (self.path / n).unlink(missing_ok=True)
        self.close()
        (self.path / "lock").unlink(missing_ok=True)
        try:
            self.path.rmdir()
        except OSError:
            pass  # something appeared that is not ours: leave it


def save_atlas(path, atlas: Atlas):
    """Write ``atlas`` to ``path`` as a byte-stable ``.npz`` (atomically)."""
    arrays = dict(atlas.data)
    arrays["spec"] = np.array(atlas.spec.to_json())
    arrays["hash"] = np.array(atlas.spec.hash)
    _atomic_write(Path(path), _npz_bytes(arrays))


def load_atlas(path) -> Atlas:
    """Read an atlas written by :func:`save_atlas`; checks that its arrays fit its parameters and
    that the stored hash is the hash of the stored parameters."""
    raw = _read_npz(path, "it is not an atlas this library wrote: check it before deleting it")
    missing = {"spec", "hash", *FIELDS} - set(raw)
    if missing:
        raise StoreError(f"{str(path)!r} is not an atlas: it lacks {sorted(missing)}")
    try:
        spec = AtlasSpec.from_json(str(raw["spec"]))
    except (ValueError, TypeError, KeyError, AttributeError) as e:
        raise StoreError(
            f"{str(path)!r}: its parameters cannot be read ({type(e).__name__}: "
            f"{str(e).splitlines()[0] if str(e) else ''}); it is not an atlas this library can use"
        ) from None
    if str(raw["hash"]) != spec.hash:
        raise StoreError(f"{str(path)!r}: the stored hash is not the hash of its parameters")
    data = {f: raw[f] for f in FIELDS}
    if any(a.shape != spec.shape for a in data.values()):
        raise StoreError(f"{str(path)!r}: the arrays do not have the grid's shape {spec.shape}")
    return Atlas(spec, data)
