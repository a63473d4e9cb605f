"""Output of a verification run: the stdout table, the Markdown report, the JSON and one
figure per fit found in the records' evidence (:mod:`softlube.verification.fit_plots`;
matplotlib, imported only when figures are asked for)."""

from __future__ import annotations

import json
from pathlib import Path

from ..numerics.files import open_atomic
from .fit_plots import fit_figure, status_text
from .records import CheckRecord, jsonable

__all__ = ["find_fits", "table", "write_report"]


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _status(r: CheckRecord) -> str:
    return status_text(r)


def table(records: list[CheckRecord], markdown: bool = False) -> str:
    """One line per record: name, expected, measured, |deviation|, tolerance, status."""
    head = ["check", "expected", "value", "measured", "|dev|", "tol", "status"]
    rows = [
        [
            r.name,
            r.expected,
            _fmt(r.expected_value),
            _fmt(r.measured),
            _fmt(r.deviation),
            _fmt(r.tolerance),
            _status(r),
        ]
        for r in records
    ]
    if markdown:
        out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        out += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
        return "\n".join(out)
    short = [[c if len(c) <= 44 else c[:41] + "..." for c in row] for row in rows]
    w = [max(len(h), *(len(r[i]) for r in short)) if short else len(h) for i, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w[i]) for i, h in enumerate(head))]
    lines += ["  ".join(c.ljust(w[i]) for i, c in enumerate(row)) for row in short]
    n_pass = sum(r.passed for r in records)
    lines.append(f"{n_pass}/{len(records)} checks passed")
    return "\n".join(lines)


def find_fits(evidence, path: str = "") -> list[tuple[str, dict]]:
    """Every fit (a dict with x, y and a slope or coefficients) in a record's evidence."""
    out = []
    if isinstance(evidence, dict):
        if "x" in evidence and "y" in evidence and ("slope" in evidence or "coef" in evidence):
            out.append((path or "fit", evidence))
        for k, v in evidence.items():
            out += find_fits(v, f"{path}.{k}" if path else str(k))
    elif isinstance(evidence, list):
        for i, v in enumerate(evidence):
            out += find_fits(v, f"{path}[{i}]")
    return out


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)[:120]


def _require_matplotlib():
    try:
        import matplotlib  # noqa: F401
    except ImportError as exc:
        raise RuntimeError(
            "figures need matplotlib: pip install 'softlube[plots]' "
            "(or pip install matplotlib); the table and JSON need nothing"
        ) from exc


def write_figures(records: list[CheckRecord], out: Path, fmt: str = "png", dpi: float = 150):
    """One figure per fit of every record, ``NAME--PATH.fmt`` in ``out``: {name: [files]}."""
    _require_matplotlib()
    files: dict[str, list[str]] = {}
    for r in records:
        fits = find_fits(r.evidence)
        for path, fit in fits:
            fig = fit_figure(fit, r, path, fits)
            fn = f"{_safe(r.name)}--{_safe(path)}.{fmt}"
            fig.savefig(out / fn, format=fmt, dpi=dpi)
            files.setdefault(r.name, []).append(fn)
    return files


def write_report(
    records: list[CheckRecord], out_dir, figures: bool = True, fmt: str = "png", dpi: float = 150
) -> dict:
    """Write report.md, records.json and (figures=True) one figure per fit into ``out_dir``
    (``fmt``: png, pdf or svg; ``dpi`` for png)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = [r.to_dict() for r in records]
    with open_atomic(out / "records.json") as fh:
        fh.write(json.dumps(jsonable(data), indent=1))
    pngs = write_figures(records, out, fmt, dpi) if figures else {}
    lines = ["# softlube verification report", "", table(records, markdown=True), ""]
    for r in records:
        lines += [
            f"## {r.name}: {_status(r)}",
            "",
            r.claim,
            "",
            f"- expected: {r.expected} = {_fmt(r.expected_value)}",
            f"- measured: {_fmt(r.measured)} (|dev| {_fmt(r.deviation)}, "
            f"tolerance {_fmt(r.tolerance)})",
            f"- why this tolerance: {r.why}",
            f"- wall time: {r.wall_s:.1f} s",
            "",
        ]
        lines += [f"![{fn}]({fn})" for fn in pngs.get(r.name, [])]
        lines.append("")
    (out / "report.md").write_text("\n".join(lines))
    return {
        "report": str(out / "report.md"),
        "json": str(out / "records.json"),
        "figures": sum(len(v) for v in pngs.values()),
    }
