"""The on-disk store of a study: finished batches, saved as they complete.

Layout of a store directory::

    study.json          what the study is (its identity) and how it is batched
    batches/b000012.nc  the outcomes of batch 12, one NetCDF file per batch

A batch file is written under a temporary name and renamed into place
(an atomic step on POSIX file systems), so a study killed at any moment
leaves only whole batches behind. :meth:`StudyStore.open` with
``resume=True`` refuses a store made for a different study, and the study
then computes only the batches that are missing.

>>> import tempfile
>>> folder = tempfile.mkdtemp()
>>> store = StudyStore.open(folder, {"name": "demo"}, batch_size=2, n_cases=4, resume=False)
>>> store.save(0, (0, 2), ({"steps": 10}, {"steps": 12}), {})
>>> store.completed(), store.load_records()[2]
({0}, {'steps': 12})
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..errors import AmbContactError, ParameterError
from ..files.interrupts import interrupt_deferred

FORMAT = 1
_MANIFEST = "study.json"
_BATCHES = "batches"


class StoreError(AmbContactError):
    """The store cannot be used for this study (wrong study, not a store, unreadable)."""


def identity_hash(identity: Mapping[str, Any]) -> str:
    """A stable digest of a study's identity (canonical JSON, SHA-256)."""
    text = json.dumps(identity, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class StudyStore:
    """A directory of finished batches; see the module notes.

    Use :meth:`open`, not the constructor.
    """

    def __init__(self, path: Path, manifest: dict):
        self.path = path
        self.manifest = manifest

    @property
    def batch_size(self) -> int:
        return int(self.manifest["batch_size"])

    @classmethod
    def open(cls, path: str | os.PathLike, identity: Mapping[str, Any], batch_size: int,
             n_cases: int, resume: bool) -> StudyStore:
        """Create a store, or reopen one to resume the same study.

        Raises
        ------
        StoreError
            If ``path`` holds finished batches and ``resume`` is False, or
            holds another study's batches.
        """
        path = Path(path)
        manifest_path = path / _MANIFEST
        digest = identity_hash(identity)
        if manifest_path.exists():
            manifest = _read_manifest(manifest_path)
            store = cls(path, manifest)
            if manifest.get("identity_hash") != digest:
                raise StoreError(f"{path} holds a different study (its study.json does not "
                                 "match this one); use another --store directory")
            if not resume and store.completed():
                raise StoreError(f"{path} already holds {len(store.completed())} finished "
                                 "batches of this study: add --resume to continue it, or use "
                                 "another --store directory")
            store._clean_partial()
            return store
        if path.exists() and any(path.iterdir()):
            raise StoreError(f"{path} is not empty and is not a study store")
        (path / _BATCHES).mkdir(parents=True, exist_ok=True)
        manifest = {"format": FORMAT, "identity_hash": digest, "batch_size": batch_size,
                    "n_cases": n_cases, "identity": identity}
        _atomic_write_text(manifest_path, json.dumps(manifest, indent=1, default=str))
        return cls(path, manifest)

    def _batch_path(self, index: int) -> Path:
        return self.path / _BATCHES / f"b{index:06d}.nc"

    def completed(self) -> set[int]:
        """Indices of the batches already stored."""
        return {int(p.stem[1:]) for p in (self.path / _BATCHES).glob("b*.nc")}

    def _clean_partial(self) -> None:
        for tmp in (self.path / _BATCHES).glob(".*.tmp*"):
            with contextlib.suppress(OSError):
                tmp.unlink()

    def save(self, index: int, cases: tuple[int, ...], records: tuple[dict, ...],
             attrs: Mapping[str, Any]) -> None:
        """Write one finished batch (atomically)."""
        names = list(records[0])
        data = {n: ("case", _column([r.get(n) for r in records])) for n in names}
        ds = xr.Dataset(data, coords={"case": ("case", np.asarray(cases, dtype=np.int64))},
                        attrs=dict(attrs))
        final = self._batch_path(index)
        tmp = final.with_name(f".{final.name}.tmp{os.getpid()}")
        with interrupt_deferred():
            ds.to_netcdf(tmp)
            os.replace(tmp, final)

    def load_records(self) -> dict[int, dict]:
        """Every stored case's outcomes, by case number."""
        out: dict[int, dict] = {}
        for index in sorted(self.completed()):
            try:
                with xr.open_dataset(self._batch_path(index)) as ds:
                    ds = ds.load()
            except (OSError, ValueError) as exc:
                raise StoreError(f"cannot read {self._batch_path(index)}: {exc} (delete it "
                                 "to have the batch recomputed)") from None
            columns = {n: ds[n].values for n in ds.data_vars}
            for j, case in enumerate(ds["case"].values):
                out[int(case)] = {n: _plain(v[j]) for n, v in columns.items()}
        return out


def _column(values: list) -> np.ndarray:
    if all(isinstance(v, str) for v in values):
        return np.array(values, dtype=object)
    return np.array([np.nan if v is None else v for v in values])


def _plain(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def _read_manifest(path: Path) -> dict:
    try:
        manifest = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise StoreError(f"cannot read {path}: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise StoreError(f"{path} is not a study store of this version of ambcontact")
    batch = manifest.get("batch_size")
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise ParameterError("study.json batch_size", batch, "a whole number >= 1")
    return manifest


def _atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)
