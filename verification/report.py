"""Output of a verification run: the stdout table, the Markdown report, the JSON and one PNG
per fit found in the records' evidence (matplotlib, Agg backend, imported only here and only
when figures are asked for)."""

from __future__ import annotations

import json
from pathlib import Path

from ..numerics.files import open_atomic
from .records import CheckRecord, jsonable

__all__ = ["find_fits", "plot_fit", "table", "write_report"]


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _status(r: CheckRecord) -> str:
    s = "pass" if r.passed else "FAIL"
    return f"{s} ({r.verdict})" if r.verdict else s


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


def _pyplot():
    try:
        import matplotlib
    except ImportError as exc:
        raise RuntimeError(
            "figures need matplotlib: pip install 'softlube[plots]' "
            "(or pip install matplotlib); the table and JSON need nothing"
        ) from exc
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_fit(fit: dict, title: str = "", ax=None):
    """Points and fitted curve of one fit dict (a SlopeFit or SeriesFit ``to_dict``)."""
    import numpy as np

    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(5.0, 3.6))
    x, y = np.asarray(fit["x"], float), np.asarray(fit["y"], float)
    xs = np.linspace(x.min(), x.max(), 200)
    if "slope" in fit:
        if fit["log_x"]:
            xs = np.geomspace(x.min(), x.max(), 200)
        u = np.log(xs) if fit["log_x"] else xs
        v = fit["intercept"] + fit["slope"] * u
        ys = np.exp(v) if fit["log_y"] else v
        label = f"slope {fit['slope']:.6g} ± {fit['stderr']:.2g}"
        ax.set_xscale("log" if fit["log_x"] else "linear")
        ax.set_yscale("log" if fit["log_y"] else "linear")
    else:
        if x.min() > 0 and x.max() > 100 * x.min():
            xs = np.geomspace(x.min(), x.max(), 200)
            ax.set_xscale("log")
        ys = sum(c * xs**q for c, q in zip(fit["coef"], fit["exponents"], strict=True))
        terms = " + ".join(
            f"{c:.5g} x^{q:g}" for c, q in zip(fit["coef"], fit["exponents"], strict=True)
        )
        label = terms if len(terms) < 60 else terms[:57] + "..."
    ax.plot(x, y, "o", label="measured")
    ax.plot(xs, ys, "-", label=label)
    if ax.get_xscale() == "log":  # a window near a decade labels minor ticks: 2 and 5 only
        from matplotlib.ticker import LogLocator

        ax.xaxis.set_minor_locator(LogLocator(base=10.0, subs=(2.0, 5.0)))
    ax.set_xlabel(fit.get("x_label", "x"))
    ax.set_ylabel(fit.get("y_label", "y"))
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=7)
    return ax


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)[:120]


def write_report(records: list[CheckRecord], out_dir, figures: bool = True) -> dict:
    """Write report.md, records.json and (figures=True) one PNG per fit into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = [r.to_dict() for r in records]
    with open_atomic(out / "records.json") as fh:
        fh.write(json.dumps(jsonable(data), indent=1))
    pngs: dict[str, list[str]] = {}
    if figures:
        plt = _pyplot()
        for r in records:
            for path, fit in find_fits(r.evidence):
                ax = plot_fit(fit, title=f"{r.name}: {path}")
                fn = f"{_safe(r.name)}--{_safe(path)}.png"
                ax.figure.tight_layout()
                ax.figure.savefig(out / fn, dpi=110)
                plt.close(ax.figure)
                pngs.setdefault(r.name, []).append(fn)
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
