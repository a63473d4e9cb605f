"""One readable figure per fit of a verification record (``softlube verify --out DIR``).

Each figure shows the measured points, the fitted curve with its coefficients in the legend,
and the expected value beside it: for a slope fit the line of the expected slope through the
points' centre, for a series fit whose constant term is the measured quantity the expected
limit as a horizontal line. The title is the record's claim in words (its ASCII symbols set
as LaTeX), the subtitle what the fit is, and a footer line gives expected, measured,
tolerance and the verdict. matplotlib is imported on first use; no pyplot state is touched.
"""

from __future__ import annotations

import math
import re
import textwrap

import numpy as np

__all__ = ["describe_path", "expected_overlay", "fit_figure", "mathtext", "status_text"]

# ASCII names in labels and claims -> mathtext
_SYMBOLS = {
    "lam": r"\lambda",
    "lambda": r"\lambda",
    "Lambda": r"\Lambda",
    "Lambda0": r"\Lambda_0",
    "Lambda2": r"\Lambda^2",
    "alpha": r"\alpha",
    "beta": r"\beta",
    "mu": r"\mu",
    "mu0": r"\mu_0",
    "eps": r"\varepsilon",
    "ahat": r"\hat\alpha",
    "pi": r"\pi",
    "phase": r"\phi",
    "h_star": "h^*",
    "h*": "h^*",
    "inf": r"\infty",
    "sqrt": r"\sqrt",
    "Dlam2": r"D_{\lambda 2}",
    "Llam2": r"L_{\lambda 2}",
    "D_smooth": r"D_{\rm smooth}",
    "L_smooth": r"L_{\rm smooth}",
    "l_f": r"\ell_f",
    "->": r"\to",
    ">>": r"\gg",
    "<<": r"\ll",
}
_WORD = re.compile(
    r"^[A-Za-z][a-z]{2,}('s)?$|^[A-Z]{2,}\d*$|^[A-Za-z0-9]+(-[A-Za-z]+)+$|^\d+(st|nd|rd|th)$"
    r"|^[A-Za-z]+_[A-Za-z_]+'s$"  # a name with an underscore and a possessive: solve_bvp's
)
_SHORT_WORDS = {"a", "an", "as", "at", "be", "by", "in", "is", "it", "of", "on", "or", "to"}


def _math_token(tok: str) -> str:
    """One token of ASCII math as mathtext (without the $ signs)."""
    if tok in _SYMBOLS:
        return _SYMBOLS[tok]
    out = re.sub(r"sqrt\(([^()]*)\)", r"\\sqrt{\1}", tok)  # sqrt(8/3) -> \sqrt{8/3}
    out = re.sub(r"\^\(([^()]*)\)", r"^{\1}", out)  # x^(1/2) -> x^{1/2}
    out = re.sub(r"\^(-?[\w.]+)", r"^{\1}", out)  # x^-3 -> x^{-3}
    out = out.replace("h*", "h^*")

    def name(m):
        return _SYMBOLS.get(m.group(0), m.group(0))

    return re.sub(r"(?<!\\)\b[A-Za-z_][A-Za-z0-9_]*|->|>>|<<", name, out)


def _parses(expr: str) -> bool:
    from matplotlib.mathtext import MathTextParser

    try:
        MathTextParser("agg").parse(f"${expr}$")
    except Exception:  # any parse failure means: keep the ASCII
        return False
    return True


def mathtext(text: str) -> str:
    """ASCII text with math (``mu / lam^(1/2)``, ``|c|``, ``h_star``) as matplotlib text
    with the symbolic runs set as mathtext (``mu / $\\lambda^{1/2}$``...). English words stay
    text; a run that mathtext cannot parse stays as written."""
    out, run = [], []

    def flush():
        if run:
            expr = r"\ ".join(_math_token(t) for t in run)
            if _parses(expr):
                out.append(f"${expr}$")
            else:  # token by token: what parses is set as math, the rest stays ASCII
                for t in run:
                    m = _math_token(t)
                    out.append(f"${m}$" if _parses(m) else t)
            run.clear()

    for tok in text.split():
        core = tok.strip("|()[],;:.")
        if (_WORD.match(core) or core.lower() in _SHORT_WORDS) and core not in _SYMBOLS:
            flush()
            out.append(tok)
        else:
            run.append(tok)
    flush()
    return " ".join(out)


def describe_path(path: str) -> str:
    """The place of a fit in a record's evidence, in words: ``per_quantity.C.series_fit`` ->
    ``C: series fit``; ``scenes.lam=2,alpha=0.1,beta=0.mu.fit`` -> ``lam=2, alpha=0.1,
    beta=0: mu: fit``."""
    s = re.sub(r"^(per_quantity|scenes|per_lam)\.", "", path)
    s = re.sub(r"(?<=[\d\]])\.(?=[A-Za-z_])", ": ", s)  # after a number or an index
    s = re.sub(r"(?<=[A-Za-z])\.(?=[A-Za-z_])", ": ", s)
    s = s.replace(",", ", ").replace("_", " ").replace("[", " ").replace("]", "")
    return re.sub(r"\s+", " ", s).strip()


def status_text(record) -> str:
    """The verdict in words: "pass"/"FAIL", or for the paper's claims and errata e.g.
    "claim confirmed: check passed", "printed statement refuted: check passed"."""
    ok = "check passed" if record.passed else "check FAILED"
    if not record.verdict:
        return "pass" if record.passed else "FAIL"
    if record.verdict == "not reached":
        return f"no numerical verdict reached: {ok}"
    subject = "printed statement" if record.name.startswith("erratum") else "claim"
    return f"{subject} {record.verdict}: {ok}"


def _close(a, b) -> bool:
    return a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300)


def _slope_sign(record, fits) -> float:
    """+1 when the record measures a fit's slope, -1 when it measures minus a slope (an order
    of convergence from an error that falls with N)."""
    for _, f in fits:
        if "slope" in f and _close(-f["slope"], record.measured):
            return -1.0
    return 1.0


def expected_overlay(record, fit, sign: float = 1.0) -> dict | None:
    """What to draw for the expected value beside ``fit``: {"kind": "slope", "slope": s} or
    {"kind": "limit", "value": v}, or None when the fit is not a measurement of it."""
    e = record.expected_value
    if not isinstance(e, (int, float)) or not math.isfinite(e):
        return None
    if "slope" in fit:
        s = sign * e
        near = abs(fit["slope"] - s) <= 0.1 * abs(s) + 0.05
        return {"kind": "slope", "slope": s} if near else None
    for c, q in zip(fit["coef"], fit["exponents"], strict=True):
        # the constant term is the measured quantity, or another estimate of it (within 1%)
        if q == 0 and (_close(c, record.measured) or abs(c - e) <= 0.01 * abs(e)):
            return {"kind": "limit", "value": float(e)}
    return None


def _fmt(v: float, digits: int = 5) -> str:
    return f"{v:.{digits}g}".replace("e-0", "e-").replace("e+0", "e")


def _series_label(fit, x_sym: str) -> str:
    terms = []
    for c, q in zip(fit["coef"], fit["exponents"], strict=True):
        power = "" if q == 0 else (x_sym if q == 1 else f"{x_sym}^{{{_fmt(q, 3)}}}")
        mag = _fmt(abs(c))
        if "e" in mag:
            m, k = mag.split("e")
            mag = rf"{m}\times10^{{{int(k)}}}"
        sign = "-" if c < 0 else "+"
        terms.append((sign, rf"{mag}\,{power}" if power else mag))
    body = " ".join(f"{s} {t}" for s, t in terms).lstrip("+ ")
    if terms and terms[0][0] == "-":
        body = "-" + body.lstrip("- ")
    return f"fit: ${body}$"


def _x_symbol(label: str) -> str:
    tok = label.split("=")[0].strip().split()[-1] if label.strip() else "x"
    sym = _SYMBOLS.get(tok, tok if re.fullmatch(r"[A-Za-z]\w?", tok) else "x")
    return sym


def _curve(fit, x):
    if "slope" in fit:
        xs = np.geomspace(x.min(), x.max(), 200) if fit["log_x"] else np.linspace(*x[[0, -1]], 200)
        u = np.log(xs) if fit["log_x"] else xs
        v = fit["intercept"] + fit["slope"] * u
        return xs, (np.exp(v) if fit["log_y"] else v)
    lo, hi = float(x.min()), float(x.max())
    log = lo > 0 and hi > 100 * lo
    xs = np.geomspace(lo, hi, 200) if log else np.linspace(lo, hi, 200)
    ys = sum(c * xs**q for c, q in zip(fit["coef"], fit["exponents"], strict=True))
    return xs, ys


def _draw_expected(ax, fit, overlay, record, x, y):
    label = f"expected: {mathtext(textwrap.shorten(record.expected, 48, placeholder=' ...'))}"
    if overlay["kind"] == "slope":
        s = overlay["slope"]
        u = np.log(x) if fit["log_x"] else x
        v = np.log(y) if fit["log_y"] else y
        xs = (
            np.geomspace(x.min(), x.max(), 50)
            if fit["log_x"]
            else np.linspace(x.min(), x.max(), 50)
        )
        us = np.log(xs) if fit["log_x"] else xs
        vs = v.mean() + s * (us - u.mean())
        ax.plot(
            xs,
            np.exp(vs) if fit["log_y"] else vs,
            "--",
            color="0.25",
            lw=1.0,
            label=f"{label} (slope {_fmt(s)})",
        )
    else:
        ax.axhline(
            overlay["value"],
            color="0.25",
            ls="--",
            lw=1.0,
            label=f"{label} = {_fmt(overlay['value'], 6)}",
        )


def fit_figure(fit: dict, record, path: str, fits=()):
    """A matplotlib Figure of one fit of ``record`` (see the module docstring)."""
    from matplotlib.figure import Figure

    from ..numerics.plotting import label_log_axes

    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    ax = fig.add_subplot()
    order = np.argsort(np.asarray(fit["x"], float))
    x, y = np.asarray(fit["x"], float)[order], np.asarray(fit["y"], float)[order]
    xs, ys = _curve(fit, x)
    ax.plot(x, y, "o", color="#1f77b4", ms=5, label="full numerics", zorder=3)
    if "slope" in fit:
        flabel = f"fit: slope {_fmt(fit['slope'], 6)} ± {_fmt(fit['stderr'], 2)}"
        ax.set_xscale("log" if fit["log_x"] else "linear")
        ax.set_yscale("log" if fit["log_y"] else "linear")
    else:
        flabel = _series_label(fit, _x_symbol(fit.get("x_label", "x")))
        if x.min() > 0 and x.max() > 100 * x.min():
            ax.set_xscale("log")
    ax.plot(xs, ys, "-", color="#d62728", lw=1.2, label=flabel)
    overlay = expected_overlay(record, fit, _slope_sign(record, fits))
    if overlay is not None:
        _draw_expected(ax, fit, overlay, record, x, y)
    ax.set_xlabel(mathtext(fit.get("x_label", "x")))
    ax.set_ylabel(mathtext(fit.get("y_label", "y")))
    label_log_axes(ax)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize=8, framealpha=0.9)
    claim = textwrap.shorten(record.claim, 150, placeholder=" ...")
    lines = textwrap.wrap(claim, 78, break_on_hyphens=False)
    title = "\n".join(mathtext(line) for line in lines)
    ax.set_title(f"{title}\n", fontsize=9, loc="left")
    ax.text(
        0.0,
        1.01,
        f"fit: {mathtext(describe_path(path))}",
        transform=ax.transAxes,
        fontsize=8,
        color="0.35",
        va="bottom",
    )
    measured = "-" if record.measured is None else _fmt(record.measured, 6)
    tol = "" if record.tolerance is None else f", tolerance {_fmt(record.tolerance, 2)}"
    footer = (
        f"{record.name}: expected {record.expected}, measured {measured}{tol}; "
        f"{status_text(record)}"
    )
    fig.supxlabel(
        "\n".join(textwrap.wrap(footer, 120)),
        fontsize=7.5,
        color="0.3",
        x=0.01,
        ha="left",
    )
    return fig
