"""The validation report: one self-contained HTML page, figures embedded as base64 PNG.

Sections: verdict and CPU-time table; per maneuver the percentage-error bar chart, the metric
table (with a likely cause where the error's shape shows one, see
:func:`~offhighway.validation.compare.diagnose`), the time histories of every excited channel (the
reference wide and dashed behind the real-time model, the error beneath, a long oscillating
history as its envelope; the channels the validation classes as not excited a line each, with no
panel and no percentage of a range near zero), the ISO 2631 seat values (ISO 5008) and the
frequency responses (comfort bench); the K&C tables of the real-time model against the multibody
bench; the fixed-step stability summary; the definitions.  Values in display units (deg, mm, bar:
:func:`~offhighway.htmlpage.display_unit`), as the K&C plots.

No external resource is referenced (no scripts, fonts or style sheets from the network); a small
inline script marks ``<body data-images-total=N data-images-decoded=M>`` once the page has loaded,
which the browser test reads.  The page's parts are :mod:`offhighway.htmlpage`'s, as every report's.
"""

from __future__ import annotations

import math

import numpy as np

from ..htmlpage import CSS, FS_SMALL, FS_TICK, FS_TITLE, SCRIPT, display_unit, error_trace, overlay, plain_axes
from ..htmlpage import esc as _e
from ..htmlpage import figure as _figure
from ..htmlpage import fmt as _fmt
from ..htmlpage import img as _img
from ..htmlpage import png_data_uri
from ..htmlpage import thin as _thin

from .compare import LEVEL_FRACTION

#: colours of the candidate (the real-time model) and the reference
RT_COLOR, REF_COLOR = "#d62728", "#1f1f1f"
RT_STYLE = dict(color=RT_COLOR, lw=1.1, label="RT", zorder=3)
MB_STYLE = dict(color=REF_COLOR, lw=2.0, ls="--", alpha=0.8, label="MB", zorder=2)
#: columns of the time histories' figure
OVERLAY_COLUMNS = 3


# ------------------------------------------------------------------------------------ figures


def _shown(m) -> bool:
    """Whether a channel gets a panel of its own: the validation's classification says the maneuver
    excites it (``excitation == "dynamic"``; a channel without metrics too)."""
    return m is None or m.kind == "scalar" or m.excitation == "dynamic"


def overlay_figure(mv, ref_label="MB", cand_label="RT"):
    """Every excited channel of ``mv``: the reference (wide, dashed, behind) and the candidate (thin,
    on top) in the channel's display unit (:func:`~offhighway.htmlpage.display_unit`: deg, mm,
    bar), the error candidate - reference beneath; a long oscillating history (the comfort bench's
    chirp) as its envelope.  None when the maneuver excites no channel."""
    metrics = {m.name: m for m in mv.metrics}
    names = [n for n in mv.aligned if _shown(metrics.get(n))]
    if not names:
        return None
    ncol = OVERLAY_COLUMNS
    nrow = max(1, math.ceil(len(names) / ncol))
    fig = _figure(14, 3.4 * nrow + 0.6)
    gs = fig.add_gridspec(nrow, ncol)
    for k, name in enumerate(names):
        cell = gs[k // ncol, k % ncol].subgridspec(2, 1, height_ratios=[2.4, 1.0], hspace=0.06)
        ax = fig.add_subplot(cell[0])
        ex = fig.add_subplot(cell[1], sharex=ax)
        rt, mb = mv.aligned[name]
        m = metrics.get(name)
        unit, f = display_unit(name, m.unit if m is not None else "")
        rt, mb = np.asarray(rt, dtype=float) * f, np.asarray(mb, dtype=float) * f
        dense = overlay(ax, [(mv.t, mb, "mb", REF_COLOR, ref_label), (mv.t, rt, "rt", RT_COLOR, cand_label)])
        ax.set_label(f"overlay:{name}")
        ex.set_label(f"error:{name}")
        error_trace(ex, mv.t, rt - mb, unit, "error", dense)
        title = name
        if m is not None:
            title += f"  NRMSE {_fmt(m.nrmse_pct, '.2f')} %" + ("" if m.passed else "  FAIL")
        if dense:
            title += "  (envelope)"
        ax.set_title(title, fontsize=FS_TITLE, color="black" if m is None or m.passed else "#b00000")
        ax.set_ylabel(unit, fontsize=FS_TICK)
        plain_axes(ax)
        ax.tick_params(labelbottom=False)
        if k == 0:
            ax.legend(fontsize=FS_SMALL, loc="best")
        if k >= len(names) - ncol:
            ex.set_xlabel("t [s]", fontsize=FS_TICK)
    cand = "real-time model" if cand_label == "RT" else cand_label
    fig.suptitle(
        f"{mv.name}: {cand} (red, on top) and the reference (black, dashed, behind); beneath each, "
        f"the error {cand_label} - {ref_label}",
        fontsize=FS_TITLE + 1,
    )
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.5 / fig.get_figheight()))
    return png_data_uri(fig)


def error_bar_figure(mv, threshold: float):
    """The channels' NRMSE and peak error [%] as bars (clipped at 4 x the threshold); a channel the
    maneuver does not excite has no bar (its percentages divide by a range near zero)."""
    ms = mv.metrics
    fig = _figure(11, 0.32 * len(ms) + 1.4)
    ax = fig.add_subplot(1, 1, 1)
    y = np.arange(len(ms))
    cap = max(4 * threshold, 1.0)

    def bar(v, m):
        if not m.excited:
            return np.nan
        return min(v, cap) if v is not None and math.isfinite(v) else cap

    nr = np.array([bar(m.nrmse_pct, m) for m in ms])
    pk = np.array([bar(m.peak_err_pct, m) for m in ms])
    colors = ["#2ca02c" if m.passed else "#d62728" for m in ms]
    ax.barh(y - 0.2, nr, height=0.4, color=colors, label="NRMSE %")
    ax.barh(y + 0.2, pk, height=0.4, color="#7f7f7f", alpha=0.6, label="peak error %")
    ax.axvline(threshold, color="k", ls="--", lw=1, label=f"threshold {threshold:g} %")
    ax.set_yticks(y)
    ax.set_yticklabels([m.name + ("" if m.excited else " (not excited)") for m in ms], fontsize=FS_TICK)
    ax.invert_yaxis()
    ax.set_xlim(0, cap * 1.02)
    ax.set_xlabel(f"error [%] (bars clipped at {cap:g} %)", fontsize=FS_TICK)
    ax.set_title(f"{mv.name}: percentage errors per channel (green: pass, red: fail)", fontsize=FS_TITLE)
    ax.legend(fontsize=FS_SMALL, loc="lower right")
    ax.tick_params(labelsize=FS_TICK)
    ax.grid(True, axis="x", lw=0.3)
    fig.tight_layout()
    return png_data_uri(fig)


def frf_figure(mv, ref_label="MB") -> str:
    outs = [o for o in mv.frf.get("rt", {}) if o in mv.frf.get("mb", {})]
    fig = _figure(12, 5.5)
    for k, o in enumerate(outs):
        ax = fig.add_subplot(2, len(outs), k + 1)
        axc = fig.add_subplot(2, len(outs), len(outs) + k + 1)
        for key, style in (("mb", {**MB_STYLE, "label": ref_label}), ("rt", RT_STYLE)):
            d = mv.frf[key][o]
            ax.loglog(d["f"], np.abs(d["H"]), **style)
            axc.semilogx(d["f"], d["coherence"], **style)
        ax.set_title(f"{o} / post z (H1)", fontsize=FS_TITLE)
        ax.set_ylabel("|H| [(m/s^2)/m]", fontsize=FS_TICK)
        plain_axes(ax)
        ax.legend(fontsize=FS_SMALL)
        axc.set_ylim(0, 1.05)
        axc.set_xlabel("f [Hz]", fontsize=FS_TICK)
        axc.set_ylabel("coherence", fontsize=FS_TICK)
        plain_axes(axc)
    fig.suptitle(
        "comfort bench: frequency responses, post displacement -> vertical acceleration", fontsize=FS_TITLE + 1
    )
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return png_data_uri(fig)


def kc_figure(kc) -> str:
    travel, rack = kc["travel"], kc["rack"]
    j0 = int(np.argmin(np.abs(rack)))
    i0 = int(np.argmin(np.abs(travel)))
    qs = ("toe", "camber", "caster", "wc_dx", "wc_dy", "damper_length")
    fig = _figure(14, 7.5)
    scale = {"rad": (180 / math.pi, "deg"), "m": (1000.0, "mm")}
    for k, q in enumerate(qs):
        ax = fig.add_subplot(2, 4, k + 1)
        f, u = scale[kc["units"][q]]
        for side, ls in (("left", "-"), ("right", "--")):
            ax.plot(
                travel * 1e3, kc["tables"][side][q][:, j0] * f, ls, color="#d62728", lw=1.2, label=f"RT tables {side}"
            )
            ax.plot(
                travel * 1e3,
                kc["bench"][side][q][:, j0] * f,
                "o" if side == "left" else "s",
                mfc="none",
                color="#1f1f1f",
                ms=5,
                label=f"MB bench {side}",
            )
        ax.set_title(f"{q} vs travel (rack {rack[j0] * 1e3:.0f} mm)", fontsize=FS_TITLE)
        ax.set_xlabel("travel [mm]", fontsize=FS_TICK)
        ax.set_ylabel(u, fontsize=FS_TICK)
        plain_axes(ax)
        if k == 0:
            ax.legend(fontsize=FS_SMALL)
    ax = fig.add_subplot(2, 4, 7)
    for side, ls in (("left", "-"), ("right", "--")):
        ax.plot(
            rack * 1e3,
            kc["tables"][side]["steer"][i0, :] * 180 / math.pi,
            ls,
            color="#d62728",
            lw=1.2,
            label=f"RT tables {side}",
        )
        ax.plot(
            rack * 1e3,
            kc["bench"][side]["steer"][i0, :] * 180 / math.pi,
            "o" if side == "left" else "s",
            mfc="none",
            color="#1f1f1f",
            ms=5,
            label=f"MB bench {side}",
        )
    ax.set_title(f"steer angle vs rack (travel {travel[i0] * 1e3:.0f} mm)", fontsize=FS_TITLE)
    ax.set_xlabel("rack [mm]", fontsize=FS_TICK)
    ax.set_ylabel("deg", fontsize=FS_TICK)
    plain_axes(ax)
    ax.legend(fontsize=FS_SMALL)
    ax = fig.add_subplot(2, 4, 8)
    T = travel * 1e3
    for j in range(rack.size):
        d = (kc["tables"]["left"]["camber"][:, j] - kc["bench"]["left"]["camber"][:, j]) * 180 / math.pi
        ax.plot(T, d, lw=1, label=f"rack {rack[j] * 1e3:.0f} mm")
    ax.set_title("camber: tables - bench (left)", fontsize=FS_TITLE)
    ax.set_xlabel("travel [mm]", fontsize=FS_TICK)
    ax.set_ylabel("deg", fontsize=FS_TICK)
    plain_axes(ax)
    ax.legend(fontsize=FS_SMALL)
    fig.suptitle(
        "K&C: the real-time model's tables (bicubic lookup) against the multibody K&C bench", fontsize=FS_TITLE + 1
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return png_data_uri(fig)


# ------------------------------------------------------------------------------------ HTML


def _pct_cells(m) -> str:
    """The NRMSE and peak-error cells of ``m``: percentages of an excited channel; of a channel the
    maneuver does not excite (the validation's classification) "not excited" -- or, for a static
    level, its offset as a share of the level -- instead of a range near zero dividing its error."""
    if m.excited:
        return f"<td class=pct>{_fmt(m.nrmse_pct, '.2f')}</td><td class=pct>{_fmt(m.peak_err_pct, '.2f')}</td>"
    if m.excitation == "level":
        return (
            f"<td class=pct>offset {_fmt(m.offset_pct, '.3g')} % of the level</td>"
            f"<td class=pct>{_fmt(m.peak_err_pct, '.2f')}</td>"
        )
    return "<td class='pct note'>not excited</td><td class='pct note'>not excited</td>"


def _metric_table(mv, threshold) -> str:
    """A row per channel (``data-excitation``: the validation's classification); errors, offsets and
    ranges in the channel's display unit."""
    rows = [
        "<table class=metrics><tr><th class=l>channel</th><th>NRMSE %</th><th>peak error %</th>"
        "<th>max |error|</th><th>offset (mean error)</th><th class=l>unit</th><th>at t [s]</th>"
        "<th>ref. range</th><th class=l>result</th>"
        "<th class=l>likely cause (only where the error's shape shows one)</th></tr>"
    ]
    for m in mv.metrics:
        unit, f = display_unit(m.name, m.unit)

        def val(v, spec=".4g", none="", f=f):
            return _fmt(None if v is None else v * f, spec, none)

        res = "<span class=pass>pass</span>" if m.passed else "<span class=fail>FAIL</span>"
        if m.excitation == "level":
            res += (
                f" <span class=note>(not excited: range &lt; {100 * LEVEL_FRACTION:g} % of the level "
                f"{val(m.level)} {_e(unit)}; offset {_fmt(m.offset_pct, '.3g')} % of the level, "
                f"NRMSE without it {_fmt(m.nrmse_dyn_pct, '.2f')} %)</span>"
            )
        elif not m.excited:
            res += (
                f" <span class=note>(not excited: range &lt; {val(m.floor, 'g', 'n/a')} {_e(unit)}; "
                "judged on max |error|)</span>"
            )
        if m.kind == "scalar":
            res += (
                f" <span class=note>(scalar: RT {val(m.values.get('rt'), '.4g', 'n/a')}, "
                f"ref. {val(m.values.get('mb'), '.4g', 'n/a')})</span>"
            )
        rows.append(
            f"<tr class='{'' if m.passed else 'fail'}' data-excitation='{_e(m.excitation)}'>"
            f"<td class=l>{_e(m.name)}</td>{_pct_cells(m)}"
            f"<td>{val(m.max_abs_err, '.4g', 'n/a')}</td><td>{val(m.offset)}</td>"
            f"<td class=l>{_e(unit)}</td>"
            f"<td>{_fmt(m.t_max_err, '.3f', '')}</td><td>{val(m.ref_range)}</td>"
            f"<td class=l>{res}</td>"
            f"<td class=l>{_e(m.cause) if m.cause else ('' if m.passed else 'not identified')}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _unexcited_rows(mv) -> str:
    """The channels the maneuver does not excite (the validation's classification): a line each
    instead of a panel of noise."""
    ms = [m for m in mv.metrics if not _shown(m) and m.name in mv.aligned]
    if not ms:
        return ""
    rows = [
        "<table class=unexcited><tr><th class=l>not excited, no panel</th><th class=l>why</th>"
        "<th>ref. range</th><th>max |error|</th><th>offset</th><th class=l>unit</th><th class=l>result</th></tr>"
    ]
    for m in ms:
        unit, f = display_unit(m.name, m.unit)
        why = (
            f"range below {100 * LEVEL_FRACTION:g} % of its level {_fmt(m.level * f, '.4g')} {unit}"
            if m.excitation == "level"
            else f"range below the noise floor {_fmt(m.floor * f, 'g')} {unit}"
        )
        rows.append(
            f"<tr class='unexcited{'' if m.passed else ' fail'}' data-channel='{_e(m.name)}'>"
            f"<td class=l>{_e(m.name)}</td><td class=l>{_e(why)}</td>"
            f"<td>{_fmt(m.ref_range * f, '.3g')}</td><td>{_fmt(m.max_abs_err * f, '.3g')}</td>"
            f"<td>{_fmt(None if m.offset is None else m.offset * f, '.3g')}</td><td class=l>{_e(unit)}</td>"
            f"<td class=l>{'<span class=pass>pass</span>' if m.passed else '<span class=fail>FAIL</span>'}"
            "</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _cpu_table(val) -> str:
    # against a measurement the first CPU column is the compared model's (rt or mb, by the row's name)
    cand = "model" if val.summary.get("kind") == "measurement" else "RT"
    rows = [
        f"<table><tr><th class=l>maneuver</th><th class=l>status</th><th>simulated [s]</th><th>CPU {cand} [s]</th>"
        f"<th>CPU ref. [s]</th><th>speedup</th><th>{cand} real-time factor</th>"
        "<th>channels passing</th>"
        "<th>worst NRMSE % (excited channels)</th></tr>"
    ]
    for mv in val.maneuvers:
        cpu = mv.cpu_s
        st = mv.sim_time_s
        rtf = (st / cpu["rt"]) if st and cpu.get("rt") else None
        ok = sum(m.passed for m in mv.metrics)
        worst = max((m.nrmse_pct for m in mv.metrics if m.nrmse_pct is not None and m.excited), default=None)
        status = (
            "<span class=pass>ok</span>"
            if mv.passed
            else (
                "<span class=fail>channels above threshold</span>"
                if mv.status == "ok"
                else "<span class=fail>run failed</span>"
            )
        )
        rows.append(
            f"<tr><td class=l><a href='#m-{_e(mv.name)}'>{_e(mv.name)}</a></td><td class=l>{status}</td>"
            f"<td>{_fmt(st, '.2f')}</td><td>{_fmt(cpu.get('rt'), '.3g')}</td><td>{_fmt(cpu.get('mb'), '.3g')}</td>"
            f"<td>{_fmt(mv.speedup, '.0f')}{'x' if mv.speedup else ''}</td><td>{_fmt(rtf, '.0f')}</td>"
            f"<td>{ok}/{len(mv.metrics)}</td><td>{_fmt(worst, '.2f')}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _seat_table(mv) -> str:
    if not mv.seat:
        return ""
    rows = ["<table><tr><th class=l>ISO 2631-1 at the seat point</th><th>RT</th><th>ref.</th><th>error %</th></tr>"]
    labels = (
        ("a_w x (Wd) [m/s^2]", ("x", "rms")),
        ("a_w y (Wd) [m/s^2]", ("y", "rms")),
        ("a_w z (Wk) [m/s^2]", ("z", "rms")),
        ("a_v (k = 1.4, 1.4, 1) [m/s^2]", ("a_v",)),
        ("VDV z [m/s^1.75]", ("z", "vdv")),
        ("MTVV z [m/s^2]", ("z", "mtvv")),
    )
    for lab, path in labels:
        a, b = mv.seat["rt"], mv.seat["mb"]
        for k in path:
            a, b = a[k], b[k]
        err = 100 * abs(a - b) / abs(b) if b else None
        rows.append(f"<tr><td class=l>{_e(lab)}</td><td>{a:.4g}</td><td>{b:.4g}</td><td>{_fmt(err, '.2f')}</td></tr>")
    rows.append("</table>")
    return "\n".join(rows)


def _frf_table(mv) -> str:
    if not mv.frf_summary:
        return ""
    rows = [
        "<table><tr><th class=l>output</th><th>RT peak [Hz]</th><th>ref. peak [Hz]</th><th>RT peak |H|</th>"
        "<th>ref. peak |H|</th><th>mean | &Delta;|H| | [dB]</th><th>max | &Delta;|H| | [dB]</th></tr>"
    ]
    for o, d in mv.frf_summary.items():
        rows.append(
            f"<tr><td class=l>{_e(o)}</td><td>{_fmt(d['rt_peak_hz'], '.2f')}</td><td>{_fmt(d['mb_peak_hz'], '.2f')}</td>"
            f"<td>{_fmt(d['rt_peak_gain'], '.4g')}</td><td>{_fmt(d['mb_peak_gain'], '.4g')}</td>"
            f"<td>{_fmt(d['mean_abs_diff_db'], '.2f')}</td><td>{_fmt(d['max_abs_diff_db'], '.2f')}</td></tr>"
        )
    rows.append(
        "</table><p class=note>|H| in (m/s^2)/m; dB differences over the bins where both coherences are &ge; 0.9.</p>"
    )
    return "\n".join(rows)


def levelling_figure(mv, ref_label="MB") -> str:
    """Strut compression (front left) and oil added over the load step, both models."""
    from .strut import strut_compression

    lv = mv.levelling["rt"]
    band = lv["dead_band_m"]
    fig = _figure(12, 4.2)
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    for key, style in (("mb", {**MB_STYLE, "label": ref_label}), ("rt", RT_STYLE)):
        r = mv.results[key]
        x = 1e3 * strut_compression(r, mv.vehicle, "fl")
        t, x, oil = _thin(np.asarray(r.t), x, 1e6 * np.asarray(r["strut_fl.oil_volume"]))
        ax1.plot(t, x, **style)
        ax2.plot(t, oil, **style)
    for y in (band, -band):
        ax1.axhline(1e3 * y, color="#888", lw=0.8, ls="--")
    for tt in (lv["t_on_s"], lv["t_off_s"]):
        ax1.axvline(tt, color="#4a7", lw=0.8)
        ax2.axvline(tt, color="#4a7", lw=0.8)
    ax1.set_title("front-left strut compression from the design length (dead band dashed)", fontsize=FS_TITLE)
    ax1.set_ylabel("mm", fontsize=FS_TICK)
    ax2.set_title("oil the levelling has added", fontsize=FS_TITLE)
    ax2.set_ylabel("cm^3", fontsize=FS_TICK)
    for ax in (ax1, ax2):
        ax.set_xlabel("t [s] (ballast on / off: green)", fontsize=FS_TICK)
        plain_axes(ax)
    ax1.legend(fontsize=FS_SMALL)
    fig.tight_layout()
    return png_data_uri(fig)


def _levelling_table(mv) -> str:
    if not mv.levelling:
        return ""
    rows = ["<table><tr><th class=l>levelling, front left</th><th>RT</th><th>ref.</th></tr>"]
    labels = (
        ("peak compression after the ballast is set on [mm]", "peak_compression_on_m", 1e3),
        ("back inside the dead band after [s]", "recovery_on_s", 1.0),
        ("oil added while loaded [cm^3]", "oil_added_m3", 1e6),
        ("peak extension after it is taken off [mm]", "peak_extension_off_m", 1e3),
        ("back inside the dead band after [s]", "recovery_off_s", 1.0),
        ("compression at the end [mm]", "final_compression_m", 1e3),
    )
    for lab, key, scale in labels:
        a, b = mv.levelling["rt"]["fl"][key], mv.levelling["mb"]["fl"][key]
        rows.append(
            f"<tr><td class=l>{_e(lab)}</td><td>{_fmt(None if a is None else a * scale, '.4g', 'never')}</td>"
            f"<td>{_fmt(None if b is None else b * scale, '.4g', 'never')}</td></tr>"
        )
    rows.append(
        f"</table><p class=note>Dead band {mv.levelling['rt']['dead_band_m'] * 1e3:g} mm of strut "
        "compression; 'back inside' = inside the band and staying there until the next change.</p>"
    )
    return "\n".join(rows)


def _strut_comfort_section(sc) -> str:
    if not sc:
        return ""
    if "error" in sc:
        return f"<div class=err>comfort comparison failed: {_e(sc['error'])}</div>"
    rows = [
        "<p>The real-time model of this tractor with its hydro-pneumatic struts against the same tractor on "
        "the file's linear stand-in spring and damper, same tracks. Seat: ISO 2631-1 weighted r.m.s. "
        "accelerations; dynamic tyre-load coefficient = std(Fz) / mean(Fz) (ground contact).</p>",
        "<table><tr><th class=l>track</th><th class=l>quantity</th><th>hydro-pneumatic</th><th>linear</th>"
        "<th>change %</th></tr>",
    ]
    labels = (
        ("a_w x [m/s^2]", "aw_x"),
        ("a_w y [m/s^2]", "aw_y"),
        ("a_w z [m/s^2]", "aw_z"),
        ("a_v [m/s^2]", "a_v"),
        ("tyre-load coefficient front left", "dlc_fl"),
        ("tyre-load coefficient front right", "dlc_fr"),
        ("tyre-load coefficient rear left", "dlc_rl"),
    )
    for track, d in sc.items():
        for lab, key in labels:
            a, b = d["hydro"][key], d["linear"][key]
            ch = 100 * (a - b) / b if b else None
            rows.append(
                f"<tr><td class=l>{_e(track)}</td><td class=l>{_e(lab)}</td><td>{a:.4g}</td><td>{b:.4g}</td>"
                f"<td>{_fmt(ch, '+.1f')}</td></tr>"
            )
    rows.append("</table>")
    return "\n".join(rows)


def _kc_section(kc) -> str:
    if kc is None:
        return "<p class=note>K&amp;C comparison not run.</p>"
    if "error" in kc:
        return f"<div class=err>K&amp;C comparison failed: {_e(kc['error'])}</div>"
    units = kc["units"]
    rows = [
        "<table><tr><th class=l>quantity</th><th>max |tables - bench| left</th><th>right</th><th class=l>unit</th></tr>"
    ]
    for q in kc["max_abs_diff"]["left"]:
        rows.append(
            f"<tr><td class=l>{_e(q)}</td><td>{kc['max_abs_diff']['left'][q]:.3g}</td>"
            f"<td>{kc['max_abs_diff']['right'][q]:.3g}</td><td class=l>{_e(units[q])}</td></tr>"
        )
    rows.append("</table>")
    g = kc["table_grid"]
    txt = (
        f"<p>Grid: {kc['travel'].size} travels over [{kc['travel'][0] * 1e3:.0f}, {kc['travel'][-1] * 1e3:.0f}] mm "
        f"x {kc['rack'].size} racks over [{kc['rack'][0] * 1e3:.0f}, {kc['rack'][-1] * 1e3:.0f}] mm; the RT tables "
        f"({g['travel'][2]} x {g['rack'][2]} points) are evaluated there with the RT model's bicubic lookup. "
        f"Largest joint residual on the bench: {kc['bench_residual']:.2g} m.</p>"
    )
    return txt + "\n".join(rows) + _img(kc_figure(kc), "K&C curves: RT tables (lines) vs multibody bench (markers)")


def _stability_section(stab) -> str:
    if stab is None:
        return "<p class=note>Stability analysis not run.</p>"
    h = stab["step"]
    rows = [
        f"<p>Chosen integration of the real-time model: <b>{_e(stab['method'])}</b>, step <b>{h * 1e3:g} ms</b>. "
        "Largest stable step from linearisations along each maneuver's run (minimum over the linearisation "
        "times; see docs/stability.md). Margin = h_max / step; below 1 the linearised step is unstable.</p>",
        "<table><tr><th class=l>maneuver</th><th>h_max euler [ms]</th><th>heun</th><th>rk3</th><th>rk4</th>"
        "<th>semi-implicit</th>"
        f"<th>margin ({_e(stab['method'])})</th><th class=l>critical mode</th><th>at t [s]</th></tr>",
    ]
    for name, d in stab["maneuvers"].items():
        if "error" in d:
            rows.append(
                f"<tr class=fail><td class=l>{_e(name)}</td><td class=l colspan=8>failed: {_e(d['error'])}</td></tr>"
            )
            continue
        hm = d["h_max"]
        cells = "".join(
            f"<td>{_fmt(None if hm.get(m) is None else hm[m] * 1e3, '.3g', 'unlimited')}</td>"
            for m in ("euler", "heun", "rk3", "rk4", "semi-implicit")
        )
        mg = d["margin"]
        cm = d["critical_mode"]
        mode = "-" if cm is None else f"{cm['name']} ({cm['freq_hz']:.2f} Hz, zeta {cm['zeta']:.3f})"
        cls = "" if d["stable"] else "fail"
        rows.append(
            f"<tr class='{cls}'><td class=l>{_e(name)}</td>{cells}<td>{_fmt(mg, '.2f', 'unlimited')}"
            f"{'' if d['stable'] else ' <span class=fail>unstable</span>'}</td><td class=l>{_e(mode)}</td>"
            f"<td>{_fmt(d['critical_time'], '.2f')}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def correlation_figure(al) -> str:
    """The measurement-to-model alignment: mean normalised correlation against the lag."""
    fig = _figure(8, 3.0)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(al.lags_s, al.correlation, color="#1f1f1f", lw=1.2)
    ax.axvline(al.offset_s, color="#d62728", lw=1, ls="--", label=f"offset {al.offset_s * 1e3:+.2f} ms")
    ax.set_xlabel("lag = offset of the measurement [s]", fontsize=FS_TICK)
    ax.set_ylabel("mean correlation", fontsize=FS_TICK)
    plain_axes(ax)
    ax.legend(fontsize=FS_TICK)
    fig.tight_layout()
    return png_data_uri(fig)


def _measurement_section(val) -> str:
    """What the measurement is, how its channels were mapped, and the time alignment."""
    s = val.summary
    ref, al = s["reference"], s.get("alignment")
    parts = []
    if ref.get("synthetic"):
        parts.append(
            "<p class=err><b>SYNTHETIC measurement</b>: made from a model run (renamed channels, logger "
            "units, seeded noise, a known time offset), not a test on a real vehicle.</p>"
        )
    parts.append(
        f"<p>File <code>{_e(ref.get('file'))}</code> ({_e(ref.get('format'))}"
        + (f", sha256 {_e(ref['sha256'][:16])}..." if ref.get("sha256") else "")
        + f"), channel map <code>{_e(ref.get('channel_map') or 'none (standard names)')}</code>; "
        f"{ref.get('samples')} samples over [{_fmt(ref.get('t_start_s'), '.3f')}, "
        f"{_fmt(ref.get('t_end_s'), '.3f')}] s of the logger's time.</p>"
    )
    rows = [
        "<table><tr><th class=l>standard channel</th><th class=l>measured channel</th><th>group</th>"
        "<th class=l>unit read</th><th>scale</th><th>offset</th><th>sign</th><th>rate [Hz]</th></tr>"
    ]
    for name, c in (ref.get("channels") or {}).items():
        rows.append(
            f"<tr><td class=l>{_e(name)}</td><td class=l>{_e(c.get('name'))}</td><td>{_e(c.get('group'))}</td>"
            f"<td class=l>{_e(c.get('unit'))}</td><td>{_fmt(c.get('scale'), 'g')}</td>"
            f"<td>{_fmt(c.get('offset'), 'g')}</td><td>{_fmt(c.get('sign'), '+d')}</td>"
            f"<td>{_fmt(c.get('rate_hz'), '.4g')}</td></tr>"
        )
    rows.append("</table>")
    parts.append("\n".join(rows))
    if al is not None:
        parts.append(
            f"<h3>Time alignment</h3><p>Offset <b>{al['offset_s'] * 1e3:+.2f} ms</b> "
            f"[{_e(al['convention'])}]; {_e(al['method'])}"
            + (
                f", against the {_e(al['against_model'])} model over {len(al['channels'])} channels "
                f"({_e(', '.join(al['channels']))}), grid step {_fmt(al['grid_step_s'] * 1e3, 'g')} ms, "
                f"search window &plusmn;{_fmt(al['max_offset_s'], 'g')} s; mean correlation at the peak "
                f"{_fmt(al['peak_correlation'], '.3f')}."
                if al["estimated"]
                else "."
            )
            + "</p>"
        )
        obj = getattr(val, "alignment", None)
        if obj is not None and obj.estimated and obj.lags_s.size:
            parts.append(_img(correlation_figure(obj), "mean normalised cross-correlation against the lag"))
    return "\n".join(parts)


def render_html(val) -> str:
    s = val.summary
    thr = s["threshold_pct"]
    measured = s.get("kind") == "measurement"
    ref = s["reference"] if measured else s["models"]["mb"]
    ref_label = "measured" if measured else ("MB" if ref["model"] == "mb" else f"ref. ({ref['model']})")
    rt = s["models"].get("rt", {})
    verdict = (
        "<span class='verdict pass'>PASS: every channel within the threshold</span>"
        if s["passed"]
        else f"<span class='verdict fail'>FAIL (exit status {s['exit_status']}): "
        + ("a model run failed" if s["exit_status"] == 3 else "channels above the threshold")
        + "</span>"
    )
    parts = [
        f"<!DOCTYPE html><html lang=en><head><meta charset='utf-8'>"
        f"<meta name='offhighway-run-id' content='{_e(s.get('run_id', ''))}'>"
        f"<title>offhighway validation: {_e(s['vehicle']['name'])}</title><style>{CSS}</style></head><body>",
        (
            f"<h1>Validation of the {_e(' and '.join(s['models']))} model{'s' if len(s['models']) > 1 else ''} "
            f"against a {'SYNTHETIC ' if ref.get('synthetic') else ''}measurement</h1>"
            if measured
            else f"<h1>Validation of the real-time model against the {'multibody' if ref['model'] == 'mb' else _e(ref['model'])} model</h1>"
        ),
        f"<p>Vehicle <b>{_e(s['vehicle']['name'])}</b> (<code>{_e(s['vehicle']['source'])}</code>). "
        + (
            f"Models: {_e('; '.join(', '.join(f'{k} {v}' for k, v in d.items()) for d in s['models'].values()))}. "
            f"Reference: the measurement <code>{_e(ref.get('file'))}</code>. "
            if measured
            else f"RT: {_e(rt.get('method'))} at {_fmt(rt.get('step', 0) * 1e3, 'g')} ms. Reference: "
            f"{_e(', '.join(f'{k} {v}' for k, v in ref.items()))}. "
        )
        + f"Threshold {thr:g} % ({_e(s['gate'])})"
        f"{'; QUICK run (shortened maneuvers)' if s.get('quick') else ''}"
        f"{'; durations overridden to ' + _fmt(s['duration_override_s']) + ' s' if s.get('duration_override_s') else ''}.</p>",
        f"<p>{verdict}</p>",
        "<nav>"
        + "".join(f"<a href='#m-{_e(mv.name)}'>{_e(mv.name)}</a>" for mv in val.maneuvers)
        + ("<a href='#strut'>strut vs linear</a>" if s.get("strut_comfort") else "")
        + "<a href='#kc'>K&amp;C</a><a href='#stability'>stability</a><a href='#defs'>definitions</a></nav>",
        ("<h2 id=measurement>The measurement</h2>" + _measurement_section(val) if measured else ""),
        "<h2 id=cpu>CPU time and overview</h2>",
        "<p class=note>CPU time of the integration proper (each model's <code>meta['cpu_s']</code>), both measured "
        "in this run; speedup = CPU ref. / CPU RT; real-time factor = simulated time / CPU RT.</p>",
        _cpu_table(val),
    ]
    for mv in val.maneuvers:
        parts.append(f"<h2 id='m-{_e(mv.name)}'>{_e(mv.name)}</h2>")
        if mv.maneuver is not None:
            parts.append(f"<p>{_e(mv.maneuver.description)}; {mv.maneuver.duration:.2f} s.</p>")
            for note in mv.maneuver.notes:
                parts.append(f"<p class=note>Note: {_e(note)}</p>")
        cov = getattr(mv, "coverage", None)
        if cov is not None:
            t0, t1 = cov["event"]
            if cov["reached"]:
                parts.append(
                    f"<p class=note>Event {t0:.3g}-{t1:.3g} s; the run reaches the "
                    f"{cov['needed_s']:.3g} s it needs.</p>"
                )
            else:
                from .coverage import advisory_line

                parts.append(f"<div class=err><b>{_e(advisory_line(cov))}</b></div>")
        for k, err in mv.errors.items():
            who = {"rt": "real-time model run", "mb": "reference model run"}.get(k, k)
            parts.append(f"<div class=err><b>{_e(who)} failed:</b> {_e(err)}</div>")
        if mv.metrics:
            parts.append(_img(error_bar_figure(mv, thr), f"{mv.name}: percentage errors per channel"))
            parts.append(_metric_table(mv, thr))
        parts.append(_seat_table(mv))
        if mv.levelling:
            parts.append("<h3>Levelling</h3>" + _levelling_table(mv))
            parts.append(_img(levelling_figure(mv, ref_label=ref_label), f"{mv.name}: strut compression and oil"))
        if mv.frf:
            parts.append("<h3>Frequency responses</h3>" + _frf_table(mv))
            parts.append(_img(frf_figure(mv, ref_label), f"{mv.name}: frequency responses of both models"))
        if mv.aligned:
            parts.append("<h3>Time histories</h3>")
            cand = getattr(mv, "model", "rt").upper()
            uri = overlay_figure(mv, ref_label, cand)
            if uri is not None:
                parts.append(_img(uri, f"{mv.name}: {cand} on the reference, every excited channel, the error beneath"))
            parts.append(_unexcited_rows(mv))
    if s.get("strut_comfort"):
        parts.append(
            "<h2 id=strut>Ride: hydro-pneumatic strut against the linear stand-in</h2>"
            + _strut_comfort_section(s["strut_comfort"])
        )
    parts.append("<h2 id=kc>Kinematics: K&amp;C tables vs the multibody bench</h2>" + _kc_section(val.kc))
    parts.append(
        "<h2 id=stability>Stability of the real-time model at the chosen step</h2>" + _stability_section(val.stability)
    )
    floors = ", ".join(f"{_e(u)}: {v:g}" for u, v in s["noise_floors"].items())
    parts.append(
        "<h2 id=defs>Definitions</h2><ul>"
        "<li>Both results are put on a common uniform time base (their overlap, the coarser output step); a "
        "result sampled finer than that base is first low-pass filtered (zero-phase Butterworth, cut-off 0.8 of "
        "the base's Nyquist frequency: 40 Hz for a 10 ms base) so that content the coarser result cannot hold "
        "does not alias into the comparison; then linear interpolation. e = RT - reference.</li>"
        "<li><b>NRMSE %</b> = 100 RMS(e) / (max(ref) - min(ref)).</li>"
        "<li><b>Peak error %</b> = 100 |max|RT| - max|ref|| / max|ref|.</li>"
        "<li><b>Max |error|</b> = max |e| in the channel's unit, at the time shown.</li>"
        f"<li><b>Pass</b>: NRMSE &le; {thr:g} %"
        + (" and peak error &le; threshold" if s["gate"] != "nrmse" else "")
        + f". A channel whose reference range is below its unit's noise floor ({floors}) is <i>not excited</i> by "
        "the maneuver; it passes when max |e| &le; the floor. A force or pressure whose range is below "
        f"{100 * LEVEL_FRACTION:g} % of its mean level is not excited either: its <b>offset</b> (the mean error) "
        "is judged against the level (&le; threshold % of it) and the NRMSE of the rest against the range.</li>"
        "<li><b>Offset</b> = mean(e), in the channel's unit.</li>"
        "<li>ISO 2631 values (ISO 5008 tracks): seat-point accelerations weighted Wd (x, y) and Wk (z), r.m.s.; "
        "a_v with k = 1.4, 1.4, 1; compared as relative errors.</li>"
        "<li>Likely causes are shown only where the error's shape shows them: a constant offset (the mean error "
        "carries &ge; 60 % of the mean square), a time lag (a shift of &le; 0.2 s removes &ge; 60 %), "
        "concentration at contact events (&ge; 60 % of the squared error within 0.1 s of a reference tyre load "
        "below 5 % of its static value or of its fastest changes), a drift (a linear trend in time carries &ge; 60 %). Otherwise the cause is reported as not identified.</li></ul>"
    )
    parts.append(f"<script>{SCRIPT}</script></body></html>")
    return "\n".join(p for p in parts if p)
