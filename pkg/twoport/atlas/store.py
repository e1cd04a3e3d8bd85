"""The atlas on disk: a folder of chunks while it is computed, one deterministic ``.npz`` when done.

The chunk store
---------------
A folder (``<out>.parts/`` beside the final file) holding ``spec.json``
(the parameters, :meth:`AtlasSpec.to_json`, and their hash) and one
``chunk_NNNNNN.npz`` per finished chunk.  Every file is written to a
temporary name in the same folder and moved into place with
:func:`os.replace` (atomic on POSIX and Windows), so a file that exists is
complete: an interrupted run loses at most the chunks in flight, and a
rerun with the same parameters computes only the chunks that are missing.
A store (or a final file) made with *other* parameters is never touched:
opening it raises :class:`StoreMismatch` (the caller chooses another
``out`` or deletes it).  Refusing, rather than starting a new store
silently, keeps one name one atlas.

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

import io
import json
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .compute import FIELDS
from .grid import AtlasSpec

__all__ = [
    "StoreMismatch",
    "Atlas",
    "ChunkStore",
    "parts_dir",
    "save_atlas",
    "load_atlas",
]

_EPOCH = (1980, 1, 1, 0, 0, 0)  # the earliest ZIP timestamp: a constant, not the time of writing


class StoreMismatch(ValueError):
    """A store or atlas file on disk holds an atlas of other parameters."""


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


def _atomic_write(path: Path, data: bytes):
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


def _read_npz(path) -> dict:
    with np.load(path, allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def parts_dir(out) -> Path:
    """The chunk store of the final file ``out``: the folder ``<out>.parts`` beside it."""
    out = Path(out)
    return out.with_name(out.name + ".parts")


class ChunkStore:
    """The folder of finished chunks of one atlas (see the module docstring).

    Opening creates the folder and its ``spec.json``, or checks that an
    existing one holds the same parameters (else :class:`StoreMismatch`).
    """

    def __init__(self, path, spec: AtlasSpec):
        self.path = Path(path)
        self.spec = spec
        meta = self.path / "spec.json"
        if meta.exists():
            held = json.loads(meta.read_text(encoding="utf-8"))
            if held.get("hash") != spec.hash:
                raise StoreMismatch(
                    f"the store {str(self.path)!r} holds an atlas of other parameters "
                    f"(hash {str(held.get('hash'))[:12]}, these are {spec.hash[:12]}): "
                    "choose another output or delete it"
                )
        else:
            self.path.mkdir(parents=True, exist_ok=True)
            doc = {"hash": spec.hash, "spec": json.loads(spec.to_json())}
            _atomic_write(meta, (json.dumps(doc, sort_keys=True, indent=1) + "\n").encode())

    def _file(self, index: int) -> Path:
        return self.path / f"chunk_{index:06d}.npz"

    def done(self) -> set:
        """Indices of the finished chunks."""
        return {i for i in range(self.spec.n_chunks) if self._file(i).exists()}

    def write(self, index: int, arrays: dict):
        """Store chunk ``index`` (atomically)."""
        n = len(self.spec.chunk_cells(index))
        if set(arrays) != set(FIELDS) or any(np.shape(a) != (n,) for a in arrays.values()):
            raise ValueError(f"chunk {index} must hold the fields {FIELDS}, each of length {n}")
        _atomic_write(self._file(index), _npz_bytes(arrays))

    def read(self, index: int) -> dict:
        """The arrays of chunk ``index``."""
        return _read_npz(self._file(index))

    def assemble(self) -> Atlas:
        """The atlas from every chunk (all must be finished)."""
        missing = sorted(set(range(self.spec.n_chunks)) - self.done())
        if missing:
            raise ValueError(f"the store lacks {len(missing)} chunks, the first is {missing[0]}")
        parts = [self.read(i) for i in range(self.spec.n_chunks)]
        data = {f: np.concatenate([p[f] for p in parts]).reshape(self.spec.shape) for f in FIELDS}
        return Atlas(self.spec, data)

    def remove(self):
        """Delete the store (after its atlas has been saved)."""
        shutil.rmtree(self.path)


def save_atlas(path, atlas: Atlas):
    """Write ``atlas`` to ``path`` as a byte-stable ``.npz`` (atomically)."""
    arrays = dict(atlas.data)
    arrays["spec"] = np.array(atlas.spec.to_json())
    arrays["hash"] = np.array(atlas.spec.hash)
    _atomic_write(Path(path), _npz_bytes(arrays))


def load_atlas(path) -> Atlas:
    """Read an atlas written by :func:`save_atlas`; checks that its arrays fit its parameters and
    that the stored hash is the hash of the stored parameters."""
    raw = _read_npz(path)
    missing = {"spec", "hash", *FIELDS} - set(raw)
    if missing:
        raise ValueError(f"{str(path)!r} is not an atlas: it lacks {sorted(missing)}")
    spec = AtlasSpec.from_json(str(raw["spec"]))
    if str(raw["hash"]) != spec.hash:
        raise ValueError(f"{str(path)!r}: the stored hash is not the hash of its parameters")
    data = {f: raw[f] for f in FIELDS}
    if any(a.shape != spec.shape for a in data.values()):
        raise ValueError(f"{str(path)!r}: the arrays do not have the grid's shape {spec.shape}")
    return Atlas(spec, data)
