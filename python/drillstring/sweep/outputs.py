"""Whether the dataset and the map in ``OUT`` are those of the points and linear results on disk.

After writing ``sweep.nc`` (or ``sweep.npz`` + ``sweep.json``) and ``map.png``, a sweep records in
``OUT/outputs.json`` a hash of everything they were made from (the point files, the linear results, the
sweep's settings, the drillstring version) with the size and modification time of each file. A resumed
sweep with nothing left to compute whose hash and files match leaves them as they are: it then needs
neither xarray nor matplotlib (their imports and the drawing are most of a resume's time).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

from .spec import Sweep
from .store import write_json

__all__ = ["OUTPUTS_FILE", "outputs_key", "current_outputs", "record_outputs"]

OUTPUTS_FILE = "outputs.json"
_FORMAT = "drillstring-sweep-outputs-1"


def outputs_key(sweep: Sweep, points: Dict[Tuple[int, ...], dict], linear: Optional[Dict[str, Any]],
                boundary: int, drawn: bool) -> str:
    """Hash of what the dataset and the map are made from: the point documents (in grid order), the linear
    results of the points and of the ``boundary`` grid (``linear`` as :func:`.linear.read_linear` gives it;
    None without a linear boundary), whether the map is drawn, the sweep's settings and the version."""
    from .. import __version__

    lin = None
    if linear is not None:
        lin = {"points": linear["points"], "grid": linear["grids"].get(str(boundary)) if boundary else None}
    doc = {"format": _FORMAT, "version": __version__, "fingerprint": sweep.fingerprint(), "name": sweep.name,
           "base_case": sweep.base.name, "plot_metric": sweep.plot_metric, "linear_boundary": sweep.linear_boundary,
           "boundary": boundary, "map": drawn, "linear": lin,
           "points": [points.get(idx) for idx in sweep.points()]}
    # sort_keys and JSON's one spelling of lists and tuples: the same documents give the same text
    return hashlib.sha256(json.dumps(doc, sort_keys=True, allow_nan=True).encode()).hexdigest()


def _stat(path: Path) -> Optional[list]:
    try:
        st = path.stat()
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns]


def current_outputs(out: Path, key: str) -> Optional[Dict[str, str]]:
    """The files (as :func:`.dataset.save_dataset` names them, plus "map") when ``OUT/outputs.json`` records
    ``key`` and every file it lists is still the one written then (same size and modification time);
    else None."""
    out = Path(out)
    try:
        doc = json.loads((out / OUTPUTS_FILE).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("format") != _FORMAT or doc.get("key") != key:
        return None
    files: Dict[str, str] = {}
    for name, (filename, stat) in doc.get("files", {}).items():
        if _stat(out / filename) != stat:
            return None
        files[name] = str(out / filename)
    return files or None


def record_outputs(out: Path, key: str, files: Dict[str, str]) -> None:
    """Records ``key`` and the files just written (each in ``out``)."""
    out = Path(out)
    listed = {name: [Path(path).name, _stat(Path(path))] for name, path in files.items()}
    write_json(out / OUTPUTS_FILE, {"format": _FORMAT, "key": key, "files": listed})
