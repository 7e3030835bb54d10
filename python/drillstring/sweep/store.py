"""Where a sweep keeps its points: one JSON file per finished point under ``OUT/points``, written atomically."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, Tuple

from ..atomic import write_text_atomically
from .spec import Sweep

__all__ = ["point_path", "prepare_out", "read_points", "write_json"]


def point_path(out: Path, index: Tuple[int, ...]) -> Path:
    """``OUT/points/<i>_<j>....json``: the file of the point at grid ``index``."""
    return out / "points" / ("_".join(str(i) for i in index) + ".json")


def write_json(path: Path, doc: Any) -> None:
    """Writes ``doc`` as JSON atomically: a point file is either complete or absent, so a sweep killed
    while writing resumes cleanly."""
    write_text_atomically(path, json.dumps(doc, indent=1, allow_nan=True))


def read_points(sweep: Sweep, out: Path) -> Dict[Tuple[int, ...], dict]:
    """The point files of ``sweep`` in ``out`` by grid index (an unreadable file counts as missing)."""
    done = {}
    for idx in sweep.points():
        p = point_path(out, idx)
        if p.exists():
            try:
                done[idx] = json.loads(p.read_text())
            except (OSError, json.JSONDecodeError):
                pass  # unreadable → recomputed
    return done


def prepare_out(sweep: Sweep, out: Path) -> None:
    """Makes ``out`` for ``sweep``, or checks that the points already there are of the same sweep."""
    (out / "points").mkdir(parents=True, exist_ok=True)
    meta = out / "sweep_meta.json"
    fp = sweep.fingerprint()
    if meta.exists():
        old = json.loads(meta.read_text()).get("fingerprint")
        if old != fp:
            raise ValueError(f"--out {out}: holds the points of a different sweep (fingerprint {old}, this sweep "
                             f"{fp}); use another directory or delete it")
    else:
        write_json(meta, {"name": sweep.name, "fingerprint": fp,
                           "axes": [{"name": a.name, "values": a.values} for a in sweep.axes],
                           "metrics": sweep.metrics, "start": sweep.start})
    (out / "base_case.toml").write_text(sweep.base.to_toml())
