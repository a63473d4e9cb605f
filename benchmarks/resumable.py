"""Run cases in worker processes, appending each finished row to a JSONL file at once, so
that an interrupted sweep resumes where it stopped (cases already in the file are skipped).
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
from pathlib import Path


def run_resumable(out, cases, keys, run_case, *args, workers=1):
    """Run ``run_case(case, *args)`` for every case not yet in ``out`` (matched on the row
    fields ``keys``, in case order); return all rows of the file."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)

    def rows():
        if not out.exists():
            return []
        return [json.loads(x) for x in out.read_text().splitlines() if x.strip()]

    done = {tuple(r[k] for k in keys) for r in rows()}
    todo = [c for c in cases if tuple(c) not in done]
    with cf.ProcessPoolExecutor(workers, max_tasks_per_child=1) as ex:
        for f in cf.as_completed([ex.submit(run_case, c, *args) for c in todo]):
            with out.open("a") as fh:  # one whole line per finished case
                fh.write(json.dumps(f.result()) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
    return rows()
