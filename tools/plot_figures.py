#!/usr/bin/python3
"""Draw the figures of the stictiond simulation study from stiction-sim output.

The study reproduces Cuadros, Munaro & Munareto, "Novel Model-Free Approach for
Stiction Compensation in Control Valves", Ind. Eng. Chem. Res. 2012, 51,
8465-8476. stiction-sim writes one folder per experiment (DATA/<name>/, with
summary.json and CSV files); this script turns those folders into PNG figures
named after the paper's figures. An experiment whose data is missing is
skipped with a one-line notice; malformed data is reported with its file and
line, and makes the exit status non-zero.

Runs with Debian's interpreter (/usr/bin/python3) and its python3-matplotlib
and python3-numpy packages; no other dependency.
"""

import argparse
from types import SimpleNamespace
import configparser
import csv
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_REFERENCE = REPO_ROOT / "config" / "reference" / "cuadros2012_table3.csv"
PAPER = "Cuadros, Munaro & Munareto 2012"

STYLE = {
    "font.size": 11,
    "axes.titlesize": 12,
    "axes.labelsize": 11,
    "legend.fontsize": 9.5,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "figure.titlesize": 14,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "savefig.bbox": "tight",
}

# Colours (matplotlib's tab palette): one per signal, one per scheme.
C_SP, C_PV, C_OP, C_STEM = "black", "tab:blue", "tab:orange", "tab:green"
PHASE_COLOURS = {"PI": None, "pulses": "#fde3c0", "proposed": "#d5f0d0"}
SCHEMES = ("pi", "pi_knocker", "proposed_knocker", "pi_cr", "proposed_cr")
SCHEME_LABELS = {
    "pi": "PI only",
    "pi_knocker": "PI + Knocker",
    "proposed_knocker": "proposed + Knocker",
    "pi_cr": "PI + CR",
    "proposed_cr": "proposed + CR",
}
SCHEME_COLOURS = {
    "pi": "tab:gray",
    "pi_knocker": "tab:orange",
    "proposed_knocker": "tab:green",
    "pi_cr": "tab:purple",
    "proposed_cr": "tab:cyan",
}
# Beyond the paper (table3-beyond): the banded supervisor and the simulation-only
# baselines, beside the paper's five schemes.
BEYOND_SCHEMES = SCHEMES + ("banded_knocker", "banded_cr", "two-move", "iol")
SCHEME_LABELS.update({
    "banded_knocker": "banded + Knocker",
    "banded_cr": "banded + CR",
    "two-move": "two-move (oracle)",
    "iol": "IOL positioner (model)",
})
SCHEME_COLOURS.update({
    "banded_knocker": "tab:red",
    "banded_cr": "tab:pink",
    "two-move": "tab:brown",
    "iol": "tab:blue",
})
TRACE_STATES = ("MANUAL", "PI", "COMPENSATING", "HOLD", "FAILSAFE")


class DataError(Exception):
    """Malformed input; the message names the file (and line)."""


class MissingData(Exception):
    """A figure's input is absent; the message names what is missing."""


# --------------------------------------------------------------------------- input


def _open_rows(path: Path):
    """Yield (line number, cells) of a CSV file, skipping blank and '#' lines."""
    try:
        with open(path, newline="") as f:
            for lineno, cells in enumerate(csv.reader(f), start=1):
                if not cells or not "".join(cells).strip():
                    continue
                if cells[0].lstrip().startswith("#"):
                    continue
                yield lineno, [c.strip() for c in cells]
    except FileNotFoundError:
        raise MissingData(f"missing {path}") from None
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise DataError(f"{path}: cannot read: {e}") from None


def read_csv(path: Path, numeric: Sequence[str], text: Sequence[str] = (),
             allowed: Dict[str, Sequence[str]] = None) -> Dict[str, np.ndarray]:
    """Read the named columns of a CSV with a header row into numpy arrays.

    numeric columns become float arrays, text columns string arrays (optionally
    checked against `allowed`). Errors name the file and line.
    """
    allowed = allowed or {}
    header: Optional[List[str]] = None
    index: Dict[str, int] = {}
    values: Dict[str, list] = {c: [] for c in (*numeric, *text)}
    for lineno, cells in _open_rows(path):
        if header is None:
            header = cells
            missing = [c for c in values if c not in header]
            if missing:
                raise DataError(f"{path}:{lineno}: header lacks column(s) {', '.join(missing)} "
                                f"(has {','.join(header)})")
            index = {c: header.index(c) for c in values}
            continue
        if len(cells) != len(header):
            raise DataError(f"{path}:{lineno}: {len(cells)} fields, the header has {len(header)}")
        for c in numeric:
            cell = cells[index[c]]
            try:
                v = float(cell)
            except ValueError:
                raise DataError(f"{path}:{lineno}: column {c}: not a number: {cell!r}") from None
            if not np.isfinite(v):
                raise DataError(f"{path}:{lineno}: column {c}: non-finite value {cell!r}")
            values[c].append(v)
        for c in text:
            cell = cells[index[c]]
            if c in allowed and cell not in allowed[c]:
                raise DataError(f"{path}:{lineno}: column {c}: unexpected value {cell!r} "
                                f"(expected one of {', '.join(allowed[c])})")
            values[c].append(cell)
    if header is None:
        raise DataError(f"{path}: empty file (no header)")
    if not values[next(iter(values))]:
        raise DataError(f"{path}: no data rows after the header")
    out = {c: np.asarray(values[c], dtype=float) for c in numeric}
    out.update({c: np.asarray(values[c], dtype=str) for c in text})
    return out


def read_json(path: Path) -> dict:
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        raise MissingData(f"missing {path}") from None
    except json.JSONDecodeError as e:
        raise DataError(f"{path}:{e.lineno}: malformed JSON: {e.msg}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise DataError(f"{path}: cannot read: {e}") from None


def get(obj: dict, key: str, path: Path, kind=None):
    """obj[key], or a DataError naming the file and the key."""
    if not isinstance(obj, dict) or key not in obj:
        raise DataError(f"{path}: no key {key!r}")
    v = obj[key]
    if kind is not None and not isinstance(v, kind):
        raise DataError(f"{path}: key {key!r} has the wrong type ({type(v).__name__})")
    return v


def read_trace(path: Path) -> Dict[str, np.ndarray]:
    tr = read_csv(path, ("t", "sp", "pv", "op", "stem"), ("state",), {"state": TRACE_STATES})
    if np.any(np.diff(tr["t"]) <= 0):
        bad = int(np.argmax(np.diff(tr["t"]) <= 0)) + 3  # +1 header, +1 1-based, +1 next row
        raise DataError(f"{path}:{bad}: time does not increase")
    return tr


def find_run(summary: dict, label: str, path: Path) -> dict:
    for run in get(summary, "runs", path, list):
        if isinstance(run, dict) and run.get("label") == label:
            return run
    raise DataError(f"{path}: no run labelled {label!r}")


def read_paper_table3(path: Path) -> Dict[Tuple[float, str], Tuple[float, float]]:
    """The paper's Table 3 (wide CSV): {(J, scheme): (IAE, VR)}."""
    header: Optional[List[str]] = None
    table: Dict[Tuple[float, str], Tuple[float, float]] = {}
    for lineno, cells in _open_rows(path):
        if header is None:
            header = cells
            if header[:2] != ["J", "S"] or len(header) % 2:
                raise DataError(f"{path}:{lineno}: expected J,S,<scheme>_iae,<scheme>_vr,...")
            continue
        if len(cells) != len(header):
            raise DataError(f"{path}:{lineno}: {len(cells)} fields, the header has {len(header)}")
        try:
            nums = [float(c) for c in cells]
        except ValueError:
            raise DataError(f"{path}:{lineno}: not a number in {','.join(cells)}") from None
        for c in range(2, len(header), 2):
            if not (header[c].endswith("_iae") and header[c + 1].endswith("_vr")):
                raise DataError(f"{path}: columns {header[c]},{header[c + 1]}: "
                                "expected <scheme>_iae,<scheme>_vr")
            table[(nums[0], header[c][:-4])] = (nums[c], nums[c + 1])
    if not table:
        raise DataError(f"{path}: no rows")
    return table


def experiment_ini(summary: dict, name: str) -> Optional[configparser.ConfigParser]:
    """The INI the experiment ran from, for what the CSVs do not record (load steps).

    summary.json names the INI as given to stiction-sim (often relative to the
    repo root); --set overrides are not recorded, so values read here describe
    the file, which the caller cross-checks against summary.json.
    """
    candidates = []
    given = summary.get("config")
    if isinstance(given, str) and given:
        p = Path(given)
        candidates += [p] if p.is_absolute() else [Path.cwd() / p, REPO_ROOT / p]
    candidates.append(REPO_ROOT / "config" / "experiments" / f"{name}.ini")
    for p in candidates:
        if p.is_file():
            ini = configparser.ConfigParser(inline_comment_prefixes=(";", "#"), strict=False)
            try:
                ini.read(p)
            except configparser.Error:
                return None
            return ini
    return None


def schedule_steps(ini: Optional[configparser.ConfigParser], key: str,
                   summary: dict) -> List[Tuple[float, float, float]]:
    """Steps of an [experiment] schedule key ("t:v, t:v"): [(t, before, after)]."""
    if ini is None or not ini.has_option("experiment", key):
        return []
    try:
        duration = float(ini.get("experiment", "duration"))
        if abs(duration - float(summary.get("duration", duration))) > 1e-9:
            return []  # the run overrode the file: its schedule is unknown
        pairs = [p.split(":") for p in ini.get("experiment", key).split(",") if p.strip()]
        points = [(float(t), float(v)) for t, v in pairs]
    except (ValueError, configparser.Error):
        return []
    return [(t, points[i - 1][1], v) for i, (t, v) in enumerate(points)
            if i > 0 and v != points[i - 1][1]]


# --------------------------------------------------------------------------- helpers


def intervals(t: np.ndarray, mask: np.ndarray) -> List[Tuple[float, float]]:
    """[start, end) time intervals where mask holds (end: next sample's time)."""
    if not mask.any():
        return []
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [(float(t[s]), float(t[e]) if e < len(t) else float(t[-1]) + dt)
            for s, e in zip(starts, ends)]


def shade_states(axes, tr) -> List[Patch]:
    """Shade HOLD (and FAILSAFE / MANUAL, if any) on every axis; legend handles."""
    handles = []
    for state, colour, hatch, text in (("HOLD", "0.35", "//", "HOLD (PI output frozen)"),
                                       ("FAILSAFE", "tab:red", "xx", "FAILSAFE"),
                                       ("MANUAL", "tab:brown", "..", "MANUAL")):
        spans = intervals(tr["t"], tr["state"] == state)
        style = dict(facecolor=matplotlib.colors.to_rgba(colour, 0.12),
                     edgecolor=matplotlib.colors.to_rgba(colour, 0.3), hatch=hatch, lw=0)
        for a, b in spans:
            for ax in axes:
                ax.axvspan(a, b, zorder=0, **style)
        if spans:
            handles.append(Patch(label=text, **style))
    return handles


def compensation_phases(tr, windows: List[dict], comp: str) -> List[Tuple[float, float, str, str]]:
    """Phases from the state column: (start, end, kind, label), kind in PI/pulses/proposed.

    A compensated stretch is "proposed" when the supervisor held in it or a window
    named proposed* lies in it, else plain PI + pulses.
    """
    on = np.isin(tr["state"], ("COMPENSATING", "HOLD"))
    phases = []
    for a, b in intervals(tr["t"], ~on):
        phases.append((a, b, "PI", "PI"))
    for a, b in intervals(tr["t"], on):
        seg = (tr["t"] >= a) & (tr["t"] < b)
        supervised = bool(np.any(tr["state"][seg] == "HOLD")) or any(
            str(w.get("name", "")).startswith("proposed") and w["start"] < b and w["end"] > a
            for w in windows)
        kind = "proposed" if supervised else "pulses"
        phases.append((a, b, kind, f"proposed + {comp}" if supervised else f"PI + {comp}"))
    return sorted(phases)


def shade_phases(axes, phases, label_ax) -> List[Patch]:
    trans = blended_transform_factory(label_ax.transData, label_ax.transAxes)
    seen = {}
    for a, b, kind, label in phases:
        colour = PHASE_COLOURS[kind]
        for ax in axes:
            if colour:
                ax.axvspan(a, b, color=colour, lw=0, zorder=-1)
            if a > phases[0][0]:
                ax.axvline(a, color="0.3", ls="--", lw=0.9, zorder=1)
        label_ax.text((a + b) / 2, 1.02, label, transform=trans, ha="center", va="bottom",
                      fontsize=10, fontweight="bold")
        if colour and kind not in seen:
            seen[kind] = Patch(color=colour, label=f"{label} phase")
    return list(seen.values())


def annotate_windows(ax, windows: List[dict], path: Path, extra: Callable[[dict], str] = None,
                     y=0.97):
    """IAE/VR of each index window, boxed at the top of ax, with the span drawn."""
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for w in windows:
        a, b = float(get(w, "start", path)), float(get(w, "end", path))
        text = (f"{w.get('name', '?')} [{a:g}, {b:g}) s\n"
                f"IAE {float(get(w, 'iae', path)):.3f} %   VR {int(get(w, 'vr', path))}")
        if extra:
            text += extra(w)
        ax.annotate("", xy=(a, y + 0.015), xytext=(b, y + 0.015), xycoords=trans,
                    arrowprops=dict(arrowstyle="|-|", color="0.25", lw=0.9,
                                    shrinkA=0, shrinkB=0, mutation_scale=3))
        ax.text((a + b) / 2, y - 0.01, text, transform=trans, ha="center", va="top", fontsize=9,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6", alpha=0.9), zorder=5)


def headroom(ax, data: np.ndarray, top=0.45, bottom=0.05):
    """y limits leaving a top fraction free for annotations."""
    lo, hi = float(np.min(data)), float(np.max(data))
    span = max(hi - lo, 1.0)
    ax.set_ylim(lo - bottom * span / (1 - top - bottom), hi + top * span / (1 - top - bottom))


def view_mask(tr, windows: Sequence[dict]) -> np.ndarray:
    """Samples after the start-up transient (from the first index window, else 10 %)."""
    starts = [float(w["start"]) for w in windows if "start" in w]
    t0 = min(starts) if starts else tr["t"][0] + 0.1 * (tr["t"][-1] - tr["t"][0])
    mask = tr["t"] >= t0
    return mask if mask.sum() > 1 else np.ones_like(mask)


def fit_ylim(ax, data: np.ndarray, pad=0.08):
    lo, hi = float(np.min(data)), float(np.max(data))
    span = max(hi - lo, 1.0)
    ax.set_ylim(lo - pad * span, hi + pad * span)


def side_legend(ax, handles=None, **kw):
    """A legend outside the axes, on the right."""
    handles = handles if handles is not None else ax.get_legend_handles_labels()[0]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0,
              framealpha=0.95, **kw)


def mark_events(axes, events: List[Tuple[float, str]], label_ax, y=0.03):
    """Dotted red lines at events on every axis, labelled at the bottom of label_ax.

    Labels closer than a tenth of the time span are staggered upwards.
    """
    trans = blended_transform_factory(label_ax.transData, label_ax.transAxes)
    lo, hi = label_ax.get_xlim()
    last_t, level = None, 0
    for t, text in sorted(events):
        for ax in axes:
            ax.axvline(t, color="tab:red", ls=":", lw=1.4, zorder=2)
        level = level + 1 if last_t is not None and t - last_t < 0.1 * (hi - lo) else 0
        last_t = t
        label_ax.text(t, y + 0.11 * (level % 3), " " + text, transform=trans, color="tab:red",
                      fontsize=9, ha="left", va="bottom", zorder=6,
                      bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))


def set_time_axis(ax, tr):
    dt = float(tr["t"][1] - tr["t"][0]) if len(tr["t"]) > 1 else 0.0
    ax.set_xlim(float(tr["t"][0]), float(tr["t"][-1]) + dt)


def trace_axes(height_ratios=(1.5, 1, 1), height: float = 2.6, width: float = 15.0):
    fig, axes = plt.subplots(len(height_ratios), 1, sharex=True,
                             figsize=(width, height * sum(height_ratios) + 1.0),
                             gridspec_kw={"height_ratios": height_ratios})
    return fig, list(np.atleast_1d(axes))


def plot_signals(ax_pv, ax_op, ax_stem, tr, alpha=1.0, label_suffix="", lw=1.0,
                 colours=(C_SP, C_PV, C_OP, C_STEM)):
    c_sp, c_pv, c_op, c_stem = colours
    ax_pv.plot(tr["t"], tr["pv"], color=c_pv, lw=lw, alpha=alpha, label="PV" + label_suffix)
    ax_pv.plot(tr["t"], tr["sp"], color=c_sp, lw=1.3, ls="--", alpha=alpha,
               label="SP" + label_suffix)
    if ax_op is not None:
        ax_op.plot(tr["t"], tr["op"], color=c_op, lw=0.8 * lw, alpha=alpha,
                   label="OP, controller output" + label_suffix)
    if ax_stem is not None:
        ax_stem.plot(tr["t"], tr["stem"], color=c_stem, lw=lw, alpha=alpha,
                     label="stem position" + label_suffix)


def label_trace_axes(ax_pv, ax_op, ax_stem, xlabel_ax):
    ax_pv.set_ylabel("PV, SP (%)")
    if ax_op is not None:
        ax_op.set_ylabel("OP (%)")
    if ax_stem is not None:
        ax_stem.set_ylabel("stem (% of span)")
    xlabel_ax.set_xlabel("time (s)")


def compensator_name(experiment: str) -> str:
    return "CR" if experiment.endswith("cr") else "Knocker"


def fmt_hz(run: dict) -> str:
    f = run.get("f_osc_measured_hz") or 0
    return (f"PI limit cycle {1 / f:.1f} s" if f > 0
            else "limit cycle not measured (f_osc_measured_hz = 0)")


# --------------------------------------------------------------------------- figures


def fig_signature(data: Path, ref: Path):
    folder = data / "signature"
    summary = read_json(folder / "summary.json")
    csv_path = folder / str(summary.get("csv", "signature.csv"))
    sig = read_csv(csv_path, ("t", "op", "stem"))
    s_meas, j_meas = float(get(summary, "S", folder / "summary.json")), float(
        get(summary, "J", folder / "summary.json"))
    valve = summary.get("valve", {})
    op, stem = sig["op"], sig["stem"]

    fig, ax = plt.subplots(figsize=(9.5, 8))
    dop = np.diff(op, prepend=op[0])
    rising = dop >= 0
    ax.plot(op, stem, color="0.8", lw=0.8, zorder=1)
    ax.plot(np.where(rising, op, np.nan), np.where(rising, stem, np.nan), color="tab:blue",
            lw=1.4, label="OP rising")
    ax.plot(np.where(~rising, op, np.nan), np.where(~rising, stem, np.nan), color="tab:red",
            lw=1.4, label="OP falling")
    lo, hi = float(min(op.min(), stem.min())), float(max(op.max(), stem.max()))
    ax.plot([lo, hi], [lo, hi], color="0.5", ls=":", lw=1, label="no friction (stem = OP)")

    # How S and J are read: at the first reversal at the top of the OP triangle,
    # the stem's last motion before it (A) and its first motion after it (B).
    moving = np.abs(np.diff(stem)) > 1e-9
    turns = np.flatnonzero(np.sign(dop[2:]) != np.sign(dop[1:-1])) + 1
    turns = [i for i in turns if op[i] >= np.median(op)]
    if turns and moving[: turns[0]].any() and moving[turns[0]:].any():
        i = turns[0]
        a = int(np.flatnonzero(moving[:i])[-1]) + 1
        b = int(np.flatnonzero(moving[i:])[0]) + i
        c = b
        while c < len(moving) and moving[c]:
            c += 1
        ax.plot(op[a], stem[a], "o", ms=9, color="black", zorder=5)
        ax.plot(op[b], stem[b], "^", ms=9, color="black", zorder=5)
        ax.plot(op[c], stem[c], "v", ms=9, color="black", zorder=5)
        ax.annotate("", xy=(op[b], stem[b] + 2.2), xytext=(op[a], stem[a] + 2.2),
                    arrowprops=dict(arrowstyle="<->", lw=1.5))
        ax.text((op[a] + op[b]) / 2, stem[a] + 3.0,
                f"S = {op[a]:.2f} − {op[b]:.2f} = {op[a] - op[b]:.2f} %", ha="center",
                va="bottom", fontsize=10.5)
        ax.annotate("", xy=(op[c] + 1.0, stem[c]), xytext=(op[c] + 1.0, stem[b]),
                    arrowprops=dict(arrowstyle="<->", lw=1.5))
        ax.text(op[c] + 1.6, (stem[b] + stem[c]) / 2, f"J = {abs(stem[b] - stem[c]):.2f} %",
                ha="left", va="center", fontsize=10.5)
        ax.annotate(f"● the stem's last motion before\n   the OP reversal at {op[i]:.0f} %",
                    xy=(op[a], stem[a]), xytext=(op[a] - 14, stem[a] - 28), fontsize=9.5,
                    arrowprops=dict(arrowstyle="->", color="0.3"))
        ax.annotate("▲ its first motion after it: the stem\n   breaks free and jumps (to ▼)",
                    xy=(op[b], stem[b]), xytext=(op[b] - 37, stem[b] - 7), fontsize=9.5,
                    arrowprops=dict(arrowstyle="->", color="0.3"))

    text = (f"measured (summary.json): S = {s_meas:.2f} %, J = {j_meas:.2f} %\n"
            f"configured valve: S = {valve.get('S', float('nan')):g} %, "
            f"J = {valve.get('J', float('nan')):g} %\n"
            "S = OP travel between the stem's last motion before an\n"
            "      OP reversal and its first motion after it\n"
            "J = the stem's jump at that first motion\n"
            f"(mean over {summary.get('reversals', '?')} reversals; OP ramp at slow rate)")
    ax.text(0.98, 0.03, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=9.5,
            multialignment="left", bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.95))
    ax.set_xlabel("controller output OP (%)")
    ax.set_ylabel("stem position (% of span)")
    ax.set_title(f"Fig. 1 (after {PAPER}): valve signature, stem vs OP\n"
                 "slow OP triangle into the valve alone (Karnopp friction, Table 1 valve)")
    ax.legend(loc="upper left")
    ax.set_aspect("equal", adjustable="datalim")
    return fig


def _trace_figure(data: Path, name: str):
    """The run of experiment `name`: its trace drawn on PV/OP/stem axes, the
    compensation phases and HOLD shaded. Shared by the Fig. 3/4 and 7/10 plots."""
    folder = data / name
    summary = read_json(folder / "summary.json")
    run = find_run(summary, name, folder / "summary.json")
    tr = read_trace(folder / str(run.get("csv", f"{name}.csv")))
    windows = get(run, "windows", folder / "summary.json", list)
    fig, axes = trace_axes()
    plot_signals(*axes, tr)
    phases = compensation_phases(tr, windows, compensator_name(name))
    phase_handles = shade_phases(axes, phases, axes[0])
    hold_handles = shade_states(axes, tr)
    return SimpleNamespace(folder=folder, summary=summary, run=run, tr=tr, windows=windows, fig=fig,
                           axes=axes, phases=phases, phase_handles=phase_handles,
                           hold_handles=hold_handles)


def _switch_figure(data: Path, name: str, fig_no: str):
    f = _trace_figure(data, name)
    folder, summary, run, tr, windows = f.folder, f.summary, f.run, f.tr, f.windows
    fig, (ax_pv, ax_op, ax_stem) = f.fig, f.axes
    phases, phase_handles, hold_handles = f.phases, f.phase_handles, f.hold_handles
    comp = compensator_name(name)
    switches = [a for a, _, kind, _ in phases if kind != "PI"]
    trans = blended_transform_factory(ax_stem.transData, ax_stem.transAxes)
    for t in switches:
        ax_stem.text(t, 0.04, f" {comp} on at {t:g} s", transform=trans, fontsize=9.5,
                     color="0.2", va="bottom")
    view = view_mask(tr, windows)
    headroom(ax_pv, np.concatenate((tr["pv"][view], tr["sp"][view])), top=0.42)
    fit_ylim(ax_op, tr["op"][view])
    fit_ylim(ax_stem, tr["stem"][view], pad=0.25)
    annotate_windows(ax_pv, windows, folder / "summary.json")
    label_trace_axes(ax_pv, ax_op, ax_stem, ax_stem)
    side_legend(ax_pv, ax_pv.get_legend_handles_labels()[0] + phase_handles + hold_handles)
    side_legend(ax_op)
    side_legend(ax_stem)
    set_time_axis(ax_stem, tr)
    fig.suptitle(f"Fig. {fig_no} (after {PAPER}): PI, then PI + {comp} "
                 f"({fmt_hz(run)}; noise σ = {summary.get('noise_sigma', '?')} %)")
    fig.tight_layout()
    return fig


def fig_knocker(data: Path, ref: Path):
    return _switch_figure(data, "knocker", "3")


def fig_cr(data: Path, ref: Path):
    return _switch_figure(data, "cr", "4")


def _schedule_figure(data: Path, name: str, fig_no: str):
    f = _trace_figure(data, name)
    folder, summary, run, tr, windows = f.folder, f.summary, f.run, f.tr, f.windows
    fig, (ax_pv, ax_op, ax_stem) = f.fig, f.axes
    phases, phase_handles, hold_handles = f.phases, f.phase_handles, f.hold_handles
    comp = compensator_name(name)
    view = view_mask(tr, windows)
    headroom(ax_pv, np.concatenate((tr["pv"][view], tr["sp"][view])), top=0.42)
    fit_ylim(ax_op, tr["op"][view])
    fit_ylim(ax_stem, tr["stem"][view], pad=0.25)

    def hold(w):
        return f"\nHOLD {float(w.get('hold_time_s', 0)):.1f} s" if w.get("hold_time_s") else ""

    annotate_windows(ax_pv, windows, folder / "summary.json", hold)
    label_trace_axes(ax_pv, ax_op, ax_stem, ax_stem)
    side_legend(ax_pv, ax_pv.get_legend_handles_labels()[0] + phase_handles + hold_handles)
    side_legend(ax_op)
    side_legend(ax_stem)
    set_time_axis(ax_stem, tr)
    first = run.get("first_hold_s", -1)
    holds = (f"; HOLD entered {run.get('hold_entries', 0)}×, first at {first:g} s"
             if first is not None and first >= 0 else "; never held")
    fig.suptitle(f"Fig. {fig_no} (after {PAPER}): PI / PI + {comp} / PI / proposed + {comp}\n"
                 f"{fmt_hz(run)}{holds}")
    fig.tight_layout()
    return fig


def fig_schedule_knocker(data: Path, ref: Path):
    return _schedule_figure(data, "schedule-knocker", "7-9")


def fig_schedule_cr(data: Path, ref: Path):
    return _schedule_figure(data, "schedule-cr", "10")


def _read_table3(data: Path):
    runs = read_csv(data / "table3" / "table3_runs.csv", ("J", "S", "realization", "iae", "vr",
                                                          "travel", "hold_time"), ("scheme",))
    unknown = sorted(set(runs["scheme"]) - set(SCHEMES))
    if unknown:
        raise DataError(f"{data / 'table3' / 'table3_runs.csv'}: unknown scheme(s) "
                        f"{', '.join(unknown)}")
    return runs


def _paper_or_none(ref: Path):
    """The paper's Table 3, or None with a notice when it is not there."""
    try:
        return read_paper_table3(ref)
    except MissingData as e:
        print(f"plot_figures: note: {e}; drawing without the paper's values", file=sys.stderr)
        return None


def _box_figure(data: Path, ref: Path, column: str, fig_no: str, ylabel: str, what: str):
    runs = _read_table3(data)
    paper = _paper_or_none(ref)
    js = np.unique(runs["J"])
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.8))
    axes = axes.ravel()
    for ax, scheme in zip(axes, SCHEMES):
        sel = runs["scheme"] == scheme
        if not sel.any():
            ax.set_title(SCHEME_LABELS[scheme])
            ax.text(0.5, 0.5, "no runs of this scheme", transform=ax.transAxes, ha="center")
            continue
        groups = [runs[column][sel & (runs["J"] == j)] for j in js]
        colour = SCHEME_COLOURS[scheme]
        bp = ax.boxplot(groups, positions=np.arange(len(js)), widths=0.55, patch_artist=True,
                        medianprops=dict(color="black", lw=1.4),
                        flierprops=dict(marker="o", ms=4, mfc="none", mec="0.3"))
        for box in bp["boxes"]:
            box.set(facecolor=colour, alpha=0.55)
        means = [g.mean() if len(g) else np.nan for g in groups]
        ax.plot(np.arange(len(js)), means, "s", ms=6, mfc="white", mec="black", zorder=4)
        if paper:
            pv = [paper.get((float(j), scheme), (np.nan, np.nan))[0 if column == "iae" else 1]
                  for j in js]
            ax.plot(np.arange(len(js)), pv, "D", ms=8, color="tab:red", mec="black", zorder=5)
        n = sorted({len(g) for g in groups})
        ax.set_title(f"{SCHEME_LABELS[scheme]}  (n = {'/'.join(map(str, n))} per J)")
        ax.set_xticks(np.arange(len(js)))
        ax.set_xticklabels([f"{j:g}" for j in js])
        ax.set_xlabel("slip jump J (% of span), S = 12 + J")
        ax.set_ylabel(ylabel)
        ax.set_ylim(bottom=0)
        top = max([float(np.nanmax(g)) for g in groups if len(g)] + [0.0])
        if paper:
            top = max(top, np.nanmax(pv))
        ax.set_ylim(0, top * 1.12 if top > 0 else 1)
    legend_ax = axes[-1]
    legend_ax.axis("off")
    counts = sorted({int(np.sum((runs["scheme"] == sc) & (runs["J"] == j)))
                     for sc in SCHEMES for j in js})
    handles = [Patch(facecolor="0.7", edgecolor="black",
                     label=f"ours: {'/'.join(map(str, counts))} noise realizations per box\n"
                     "(box: quartiles, whiskers: 1.5 IQR)"),
               Line2D([], [], color="black", lw=1.4, label="ours: median"),
               Line2D([], [], marker="s", ls="none", mfc="white", mec="black", ms=7,
                      label="ours: mean")]
    if paper:
        handles.append(Line2D([], [], marker="D", ls="none", color="tab:red", mec="black", ms=8,
                              label="paper's Table 3 mean"))
    legend_ax.legend(handles=handles, loc="center", fontsize=11, frameon=True,
                     title=f"{what} over the 100 s window of each scheme", title_fontsize=11)
    fig.suptitle(f"Fig. {fig_no} (after {PAPER}): {what} per scheme vs J "
                 "(schedule-knocker / schedule-cr, Table 3 grid)")
    fig.tight_layout()
    return fig


def fig_iae_box(data: Path, ref: Path):
    return _box_figure(data, ref, "iae", "11", "IAE, mean |SP − PV| (%)", "IAE")


def fig_vr_box(data: Path, ref: Path):
    return _box_figure(data, ref, "vr", "12", "VR, stem reversals (count)", "valve reversals VR")


def fig_setpoint(data: Path, ref: Path):
    folder = data / "setpoint"
    spath = folder / "summary.json"
    summary = read_json(spath)
    run = find_run(summary, "setpoint_proposed+knocker", spath)
    tr = read_trace(folder / str(run.get("csv", "setpoint_proposed+knocker.csv")))
    other, other_run = None, None
    try:
        other_run = find_run(summary, "setpoint_pi+knocker", spath)
        other = read_trace(folder / str(other_run.get("csv", "setpoint_pi+knocker.csv")))
    except (MissingData, DataError) as e:
        print(f"plot_figures: note: fig13 without the PI + Knocker run: {e}", file=sys.stderr)
        other_run = None

    fig, (ax_pv, ax_op, ax_stem) = trace_axes()
    if other is not None:
        ax_pv.plot(other["t"], other["pv"], color="tab:purple", lw=0.9, alpha=0.55,
                   label="PV, PI + Knocker\n(for comparison)")
        ax_stem.plot(other["t"], other["stem"], color="tab:purple", lw=0.9, alpha=0.55,
                     label="stem, PI + Knocker\n(for comparison)")
    plot_signals(ax_pv, ax_op, ax_stem, tr, lw=1.3)
    hold_handles = shade_states((ax_pv, ax_op, ax_stem), tr)

    events = []
    sp_change = np.flatnonzero(np.diff(tr["sp"]) != 0) + 1
    for i in sp_change:
        events.append((float(tr["t"][i]), f"SP {tr['sp'][i - 1]:g} → {tr['sp'][i]:g} %"))
    ini = experiment_ini(summary, "setpoint")
    for t, before, after in schedule_steps(ini, "load", summary):
        events.append((t, f"load {before:g} → {after:g} %"))
    if not any(e[1].startswith("load") for e in events):
        print("plot_figures: note: fig13: load step not marked (the INI it ran from was not found"
              " or differs)", file=sys.stderr)
    on = np.flatnonzero(tr["state"] != "PI")
    if len(on):
        events.append((float(tr["t"][on[0]]), "compensation on"))
    set_time_axis(ax_stem, tr)
    mark_events((ax_pv, ax_op, ax_stem), sorted(events), ax_stem)

    windows = get(run, "windows", spath, list)
    view = view_mask(tr, windows)
    pv_view = [tr["pv"][view], tr["sp"][view]]
    if other is not None:
        pv_view.append(other["pv"][view_mask(other, windows)])
    headroom(ax_pv, np.concatenate(pv_view), top=0.45)
    fit_ylim(ax_op, tr["op"][view])
    fit_ylim(ax_stem, tr["stem"][view], pad=0.15)
    others = {w.get("name"): w for w in (other_run or {}).get("windows", [])}

    def compare(w):
        o = others.get(w.get("name"))
        if not o:
            return ""
        return f"\nPI + Knocker: {float(o['iae']):.3f} %, VR {int(o['vr'])}"

    annotate_windows(ax_pv, windows, spath, compare)
    label_trace_axes(ax_pv, ax_op, ax_stem, ax_stem)
    side_legend(ax_pv)
    side_legend(ax_op, ax_op.get_legend_handles_labels()[0] + hold_handles)
    side_legend(ax_stem)
    set_time_axis(ax_stem, tr)
    first = run.get("first_hold_s", -1)
    fig.suptitle(f"Fig. 13 (after {PAPER}): proposed + Knocker under a set-point change and a "
                 f"load step\nJ = {summary.get('valve', {}).get('J', '?')} %; HOLD entered "
                 f"{run.get('hold_entries', 0)}×, first at {first:g} s; {fmt_hz(run)}")
    fig.tight_layout()
    return fig


def fig_pilot(data: Path, ref: Path):
    folder = data / "pilot"
    spath = folder / "summary.json"
    summary = read_json(spath)
    variants = (("pi", "PI only"), ("pi+knocker", "PI + Knocker"),
                ("proposed+knocker", "proposed + Knocker"))
    traces = []
    for v, title in variants:
        run = find_run(summary, f"pilot_{v}", spath)
        traces.append((run, read_trace(folder / str(run.get("csv", f"pilot_{v}.csv"))), title))

    ini = experiment_ini(summary, "pilot")
    loads = schedule_steps(ini, "load", summary)
    if not loads:
        print("plot_figures: note: fig15: load step not marked (the INI it ran from was not found"
              " or differs)", file=sys.stderr)
    fig, axes = plt.subplots(3, 2, sharex=True, figsize=(16, 11))
    views = [(tr, view_mask(tr, run.get("windows", []))) for run, tr, _ in traces]
    pv_all = np.concatenate([np.concatenate((tr["pv"][v], tr["sp"][v])) for tr, v in views])
    op_all = np.concatenate([tr["op"][v] for tr, v in views])
    for (run, tr, title), (ax_pv, ax_op) in zip(traces, axes):
        set_time_axis(ax_op, tr)
        plot_signals(ax_pv, ax_op, None, tr)
        holds = shade_states((ax_pv, ax_op), tr)
        events = [(float(tr["t"][i]), f"SP {tr['sp'][i - 1]:g} → {tr['sp'][i]:g} %")
                  for i in np.flatnonzero(np.diff(tr["sp"]) != 0) + 1]
        events += [(t, f"load {b:g} → {a:g} %") for t, b, a in loads]
        on = np.flatnonzero(tr["state"] != "PI")
        if len(on):
            events.append((float(tr["t"][on[0]]), "pulses on"))
        mark_events((ax_pv, ax_op), events, ax_op)
        headroom(ax_pv, pv_all, top=0.25, bottom=0.05)
        fit_ylim(ax_op, op_all)
        ax_op.set_ylim(ax_op.get_ylim()[0] - 0.25 * np.ptp(op_all), ax_op.get_ylim()[1])
        parts = []
        for w in run.get("windows", []):
            parts.append(f"{w.get('name')} [{w['start']:g}, {w['end']:g}) s: IAE "
                         f"{float(w['iae']):.3f} %, VR {int(w['vr'])}, "
                         f"stem travel {float(w.get('stem_travel', 0)):.0f} %"
                         + (f", HOLD {float(w['hold_time_s']):.1f} s"
                            if w.get("hold_time_s") else ""))
        ax_pv.set_title(title, loc="left", fontsize=12, fontweight="bold")
        ax_pv.set_title("; ".join(parts), loc="right", fontsize=9.5)
        ax_op.set_title(f"{title}: controller output", loc="left", fontsize=11)
        ax_pv.set_ylabel("PV, SP (%)")
        ax_op.set_ylabel("OP (%)")
        ax_pv.legend(handles=ax_pv.get_legend_handles_labels()[0] + holds, loc="upper left",
                     ncol=3, framealpha=0.9)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    valve = summary.get("valve", {})
    fig.suptitle(f"Fig. 15-17 (after {PAPER}): simulated pilot-plant flow loop "
                 f"(eq. 9 process, S = {valve.get('S', '?')} %, J = {valve.get('J', '?')} %)")
    fig.tight_layout()
    return fig


def fig_table3(data: Path, ref: Path):
    path = data / "table3" / "table3.csv"
    rows = read_csv(path, ("J", "S", "iae_mean", "iae_std", "vr_mean", "vr_std"), ("scheme",))
    paper = _paper_or_none(ref)
    fig, axes = plt.subplots(1, 2, figsize=(15, 6.4))
    handles = []
    for ax, col, ylabel in ((axes[0], "iae", "IAE, mean |SP − PV| (%), log scale"),
                            (axes[1], "vr", "VR, stem reversals per 100 s window")):
        for k, scheme in enumerate(SCHEMES):
            sel = rows["scheme"] == scheme
            if not sel.any():
                continue
            order = np.argsort(rows["J"][sel])
            j = rows["J"][sel][order]
            colour = SCHEME_COLOURS[scheme]
            ours = ax.errorbar(j + (k - 2) * 0.03, rows[f"{col}_mean"][sel][order],
                               yerr=rows[f"{col}_std"][sel][order], color=colour, lw=1.8,
                               capsize=3, marker="o", ms=4,
                               label=f"{SCHEME_LABELS[scheme]}: ours (mean ± sd)")
            if ax is axes[0]:
                handles.append(ours)
            if paper:
                pj = sorted(pjj for pjj, s in paper if s == scheme)
                pv = [paper[(pjj, scheme)][0 if col == "iae" else 1] for pjj in pj]
                mark, = ax.plot(pj, pv, "D", ls="none", ms=8, mfc=colour, mec="black",
                                label=f"{SCHEME_LABELS[scheme]}: paper")
                if ax is axes[0]:
                    handles.append(mark)
        ax.set_xlabel("slip jump J (% of span), S = 12 + J")
        ax.set_ylabel(ylabel)
    axes[0].set_yscale("log")
    axes[0].yaxis.set_major_locator(matplotlib.ticker.FixedLocator(
        [0.05, 0.1, 0.2, 0.3, 0.5, 1, 2, 3, 5]))
    axes[0].yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    axes[0].yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[1].set_ylim(bottom=0)
    axes[0].set_title("IAE per scheme vs J")
    axes[1].set_title("valve reversals per scheme vs J")
    # One legend column per scheme: ours above the paper's.
    fig.legend(handles=handles, loc="lower center", ncol=len(SCHEMES), fontsize=9.5,
               frameon=True, bbox_to_anchor=(0.5, -0.005))
    fig.suptitle(f"Table 3 (after {PAPER}): our means (lines, ± 1 sd over the realizations) vs "
                 "the paper's (diamonds)")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


def fig_setpoint_banded(data: Path, ref: Path):
    """Fig. 13 beyond the paper: the paper's supervisor and the banded one, same run."""
    folder = data / "setpoint"
    spath = folder / "summary.json"
    summary = read_json(spath)
    runs = []
    for label, title in (("setpoint_proposed+knocker", "proposed + Knocker (the paper's)"),
                         ("setpoint_banded+knocker", "banded + Knocker (beyond the paper)")):
        run = find_run(summary, label, spath)
        runs.append((run, read_trace(folder / str(run.get("csv", label + ".csv"))), title))
    fig, axes = trace_axes(height_ratios=(1.3, 1.3, 1), height=2.5)
    ax_stem = axes[-1]
    events = []
    tr0 = runs[0][1]
    for i in np.flatnonzero(np.diff(tr0["sp"]) != 0) + 1:
        events.append((float(tr0["t"][i]), f"SP {tr0['sp'][i - 1]:g} → {tr0['sp'][i]:g} %"))
    for t, before, after in schedule_steps(experiment_ini(summary, "setpoint"), "load", summary):
        events.append((t, f"load {before:g} → {after:g} %"))
    windows = get(runs[0][0], "windows", spath, list)
    view = view_mask(tr0, windows)
    pv_all = np.concatenate([np.concatenate((tr["pv"][view], tr["sp"][view])) for _, tr, _ in runs])
    stem_colours = ("tab:green", "tab:red")
    for (run, tr, title), ax, colour in zip(runs, axes[:2], stem_colours):
        ax.plot(tr["t"], tr["pv"], color=C_PV, lw=1.0, label="PV")
        ax.plot(tr["t"], tr["sp"], color=C_SP, lw=1.3, ls="--", label="SP")
        holds = shade_states((ax,), tr)
        ax_stem.plot(tr["t"], tr["stem"], color=colour, lw=1.1, label=f"stem, {title}")
        headroom(ax, pv_all, top=0.35)
        # Each HOLD stretch: the error it kept (mean |e|, and the offset).
        trans = blended_transform_factory(ax.transData, ax.transAxes)
        for h in run.get("holds", []):
            a, b = float(get(h, "start", spath)), float(get(h, "end", spath))
            if b - a < 5.0:  # a short probe the band rejected: unlabelled (boxes would overlap)
                continue
            ax.text((a + b) / 2, 0.04, f"|e| {float(get(h, 'mean_abs_e', spath)):.2f}\n"
                    f"off {float(get(h, 'mean_e', spath)):+.2f}", transform=trans, ha="center",
                    va="bottom", fontsize=8.5,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.6", alpha=0.9))
        parts = [f"{w.get('name')}: IAE {float(w['iae']):.3f} %, VR {int(w['vr'])}"
                 for w in run.get("windows", [])]
        ax.set_title(title, loc="left", fontsize=12, fontweight="bold")
        ax.text(0.01, 0.97, "; ".join(parts), transform=ax.transAxes, ha="left", va="top",
                fontsize=9.5, bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6",
                                        alpha=0.9), zorder=5)
        ax.set_ylabel("PV, SP (%)")
        side_legend(ax, ax.get_legend_handles_labels()[0] + holds)
    set_time_axis(ax_stem, tr0)
    mark_events(axes, sorted(events), ax_stem)
    fit_ylim(ax_stem, np.concatenate([tr["stem"][view] for _, tr, _ in runs]), pad=0.15)
    ax_stem.set_ylabel("stem (% of span)")
    ax_stem.set_xlabel("time (s)")
    side_legend(ax_stem)
    fig.suptitle("Fig. 13 beyond the paper: the same set-point run under the paper's supervisor "
                 "and the banded one\n(boxes: mean |SP − PV| and held offset SP − PV, %, of each "
                 "HOLD of 5 s or more at its set point)")
    fig.tight_layout()
    return fig


def fig_table3_beyond(data: Path, ref: Path):
    """Every scheme of table3-beyond: IAE and VR per J, and the trade-off vs PI + Knocker."""
    path = data / "table3-beyond" / "table3.csv"
    rows = read_csv(path, ("J", "S", "iae_mean", "iae_std", "vr_mean", "vr_std"), ("scheme",))
    unknown = sorted(set(rows["scheme"]) - set(BEYOND_SCHEMES))
    if unknown:
        raise DataError(f"{path}: unknown scheme(s) {', '.join(unknown)}")
    present = [sc for sc in BEYOND_SCHEMES if np.any(rows["scheme"] == sc)]
    fig, axes = plt.subplots(1, 3, figsize=(18, 6.2), gridspec_kw={"width_ratios": (1, 1, 1.1)})

    def series(scheme, col):
        sel = rows["scheme"] == scheme
        order = np.argsort(rows["J"][sel])
        return rows["J"][sel][order], rows[f"{col}_mean"][sel][order]

    handles = []
    for k, scheme in enumerate(present):
        colour = SCHEME_COLOURS[scheme]
        dash = "--" if scheme in ("two-move", "iol") else "-"
        for ax, col in ((axes[0], "iae"), (axes[1], "vr")):
            j, m = series(scheme, col)
            line, = ax.plot(j, np.maximum(m, 0.1 if col == "vr" else 1e-3), color=colour, ls=dash,
                            marker="o", ms=4, lw=1.7, label=SCHEME_LABELS[scheme])
            if col == "iae":
                handles.append(line)
    for ax, ylabel, title in ((axes[0], "IAE, mean |SP − PV| (%), log scale", "IAE vs J"),
                              (axes[1], "VR per 100 s window, log scale", "valve reversals vs J")):
        ax.set_yscale("log")
        ax.set_xlabel("slip jump J (% of span), S = 12 + J")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[0].yaxis.set_major_locator(matplotlib.ticker.FixedLocator([0.1, 0.15, 0.2, 0.3, 0.5, 1, 2]))
    axes[1].yaxis.set_major_locator(matplotlib.ticker.FixedLocator([0.3, 1, 3, 10, 30, 100, 300]))
    # The trade-off: median over J of each scheme's ratio to PI + Knocker.
    ax = axes[2]
    if "pi_knocker" in present:
        jk, iae_k = series("pi_knocker", "iae")
        _, vr_k = series("pi_knocker", "vr")
        top = 1.25
        offsets = {"proposed_knocker": (6, 8), "proposed_cr": (6, 8), "banded_knocker": (6, 6),
                   "banded_cr": (6, -14), "pi_cr": (6, 2)}
        for scheme in present:
            j, iae = series(scheme, "iae")
            _, vr = series(scheme, "vr")
            if not np.array_equal(j, jk):
                continue
            ri, rv = float(np.median(iae / iae_k)), float(np.median(vr / vr_k))
            text = f"{SCHEME_LABELS[scheme]} ({ri:.2f}, {rv:.2f})"
            if ri > top:  # PI alone is far above: say so at the top edge
                ax.annotate(f"{text} ↑", (rv, top), xytext=(0, -14), textcoords="offset points",
                            ha="center", fontsize=9, color=SCHEME_COLOURS[scheme])
                continue
            ax.plot(rv, ri, "o", ms=10, color=SCHEME_COLOURS[scheme], mec="black")
            ax.annotate(text, (rv, ri), xytext=offsets.get(scheme, (6, 4)),
                        textcoords="offset points", fontsize=9)
        ax.set_ylim(0.3, top)
        floor = float(np.median(0.2 * np.sqrt(2 / np.pi) / iae_k))
        ax.axhline(floor, color="0.4", ls=":", lw=1.2)
        ax.text(0.012, floor, " noise alone (σ 0.2 %: 0.16 %)", va="bottom", fontsize=9,
                color="0.3")
    ax.set_xscale("log")
    ax.set_xlim(0.01, 20)
    ax.set_xlabel("VR / VR of PI + Knocker (median over J), log scale")
    ax.set_ylabel("IAE / IAE of PI + Knocker (median over J)")
    ax.set_title("trade-off: lower left is better")
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 9), fontsize=9.5,
               frameon=True, bbox_to_anchor=(0.5, -0.005))
    fig.suptitle("Table 3 grid beyond the paper: the paper's schemes, the banded supervisor and "
                 "the oracle/model baselines (table3-beyond; means over the realizations)")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


# --------------------------------------------------------------------------- registry


@dataclass(frozen=True)
class FigureSpec:
    filename: str
    description: str
    inputs: Tuple[str, ...]  # required files, relative to --data
    draw: Callable[[Path, Path], "matplotlib.figure.Figure"]
    uses_reference: bool = False


FIGURES: Tuple[FigureSpec, ...] = (
    FigureSpec("fig01_signature.png", "Fig. 1: valve signature, stem vs OP, S and J read off",
               ("signature/summary.json", "signature/signature.csv"), fig_signature),
    FigureSpec("fig03_knocker.png", "Fig. 3: PV/SP, OP, stem; PI then PI + Knocker at 150 s",
               ("knocker/summary.json", "knocker/knocker.csv"), fig_knocker),
    FigureSpec("fig04_cr.png", "Fig. 4: PV/SP, OP, stem; PI then PI + CR at 150 s",
               ("cr/summary.json", "cr/cr.csv"), fig_cr),
    FigureSpec("fig07_schedule_knocker.png",
               "Fig. 7-9: PI / PI + Knocker / PI / proposed schedule, HOLD and window IAE/VR",
               ("schedule-knocker/summary.json", "schedule-knocker/schedule-knocker.csv"),
               fig_schedule_knocker),
    FigureSpec("fig10_schedule_cr.png",
               "Fig. 10: PI / PI + CR / PI / proposed schedule, HOLD and window IAE/VR",
               ("schedule-cr/summary.json", "schedule-cr/schedule-cr.csv"), fig_schedule_cr),
    FigureSpec("fig11_iae_box.png", "Fig. 11: IAE box plots per scheme vs J, paper means",
               ("table3/table3_runs.csv",), fig_iae_box, True),
    FigureSpec("fig12_vr_box.png", "Fig. 12: VR box plots per scheme vs J, paper means",
               ("table3/table3_runs.csv",), fig_vr_box, True),
    FigureSpec("fig13_setpoint.png",
               "Fig. 13: proposed + Knocker under SP change and load step (PI + Knocker faint)",
               ("setpoint/summary.json", "setpoint/setpoint_proposed+knocker.csv"), fig_setpoint),
    FigureSpec("fig15_pilot.png", "Fig. 15-17: pilot loop, PI / PI + Knocker / proposed",
               ("pilot/summary.json", "pilot/pilot_pi.csv", "pilot/pilot_pi+knocker.csv",
                "pilot/pilot_proposed+knocker.csv"), fig_pilot),
    FigureSpec("table3_comparison.png", "Table 3: our IAE and VR means vs the paper's, per J",
               ("table3/table3.csv",), fig_table3, True),
    FigureSpec("fig13b_setpoint_banded.png",
               "Beyond the paper: the set-point run, proposed vs banded supervisor, HOLD errors",
               ("setpoint/summary.json", "setpoint/setpoint_proposed+knocker.csv",
                "setpoint/setpoint_banded+knocker.csv"), fig_setpoint_banded),
    FigureSpec("table3_beyond.png",
               "Beyond the paper: every scheme on the Table 3 grid, IAE/VR and the trade-off",
               ("table3-beyond/table3.csv",), fig_table3_beyond),
)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="plot_figures.py",
        description="Draw the figures of the stiction-compensation study (" + PAPER +
        ") from stiction-sim output folders DATA/<experiment>/ as PNG files.",
        epilog="DATA is what tools/reproduce (or stiction-sim --out DATA/<name>) writes; "
        "--list shows each figure, its inputs and whether they are there. Experiments whose "
        "data is missing are skipped with a notice. Exit status: 0 when every figure with data "
        "was drawn, 1 when some input was malformed (the message names its file and line), "
        "2 on usage errors.")
    p.add_argument("--data", type=Path, default=Path("out"),
                   help="folder holding one stiction-sim output folder per experiment "
                        "(default: out)")
    p.add_argument("--figures", type=Path, default=None,
                   help="where to write the PNGs (default: DATA/figures)")
    p.add_argument("--reference", type=Path, default=DEFAULT_REFERENCE,
                   help="the paper's Table 3 as CSV (default: %(default)s)")
    p.add_argument("--only", nargs="+", metavar="NAME", default=None,
                   help="draw only these figures (file name with or without .png, e.g. "
                        "fig03_knocker)")
    p.add_argument("--dpi", type=int, default=150, help="resolution (default: %(default)s)")
    p.add_argument("--list", action="store_true",
                   help="print what would be drawn from DATA (and what is missing), draw nothing")
    return p


def select(figures: Sequence[FigureSpec], only: Optional[Sequence[str]]) -> List[FigureSpec]:
    if not only:
        return list(figures)
    wanted = {o[:-4] if o.endswith(".png") else o for o in only}
    known = {f.filename[:-4] for f in figures}
    unknown = sorted(wanted - known)
    if unknown:
        raise ValueError(f"unknown figure(s) {', '.join(unknown)}; "
                         f"known: {', '.join(sorted(known))}")
    return [f for f in figures if f.filename[:-4] in wanted]


def missing_inputs(spec: FigureSpec, data: Path) -> List[Path]:
    return [data / p for p in spec.inputs if not (data / p).is_file()]


def main(argv: Sequence[str]) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    figures_dir = args.figures if args.figures is not None else args.data / "figures"
    try:
        specs = select(FIGURES, args.only)
    except ValueError as e:
        parser.error(str(e))

    if args.list:
        for spec in specs:
            missing = missing_inputs(spec, args.data)
            status = "missing " + ", ".join(map(str, missing)) if missing else "ready"
            print(f"{figures_dir / spec.filename}: {spec.description} [{status}]")
        return 0

    if not args.data.is_dir():
        print(f"plot_figures: no data folder {args.data}", file=sys.stderr)
        return 2
    figures_dir.mkdir(parents=True, exist_ok=True)
    drawn, skipped, failed = 0, 0, 0
    for spec in specs:
        missing = missing_inputs(spec, args.data)
        if missing:
            print(f"skip {spec.filename}: missing {', '.join(map(str, missing))}")
            skipped += 1
            continue
        try:
            with matplotlib.rc_context(STYLE):
                fig = spec.draw(args.data, args.reference)
                try:
                    fig.savefig(figures_dir / spec.filename, dpi=args.dpi)
                finally:
                    plt.close(fig)
        except MissingData as e:
            print(f"skip {spec.filename}: {e}")
            skipped += 1
            continue
        except DataError as e:
            print(f"plot_figures: error: {spec.filename}: {e}", file=sys.stderr)
            failed += 1
            continue
        print(f"wrote {figures_dir / spec.filename}")
        drawn += 1
    print(f"plot_figures: {drawn} drawn, {skipped} skipped, {failed} failed "
          f"(figures in {figures_dir})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
