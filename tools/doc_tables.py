#!/usr/bin/python3
"""The documents' result tables, generated from the results files, so that a number in README.md
or docs/ is always one that `make validate` or `make bench-full` measured.

  doc_tables.py            rewrite every table between <!-- table:NAME --> and <!-- /table:NAME -->
  doc_tables.py --check    exit 1 naming each table that differs from its results file (CTest doc_tables)

Results files in docs/results/: validation.json (tools/validate.py), bench.json and
bench_full.json (bench/run_cases.py), options.json (bench/options.py), approximations.json
(bench/approximations.py), collapse_aspect.json (tools/collapse_aspect.py), rondon.json and
rondon_pore_pressure.json (tools/rondon.py), lobovsky.json (tools/lobovsky.py), wavemaker.json
(tools/wavemaker.py), standing_wave_study.json (tools/standing_wave.py); the peers' times in
bench/peers.json."""
import json
import os
import re
import sys

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(SRC, "docs", "results")
DOCS = [os.path.join(SRC, "README.md"), os.path.join(SRC, "docs", "VALIDATION.md"),
        os.path.join(SRC, "docs", "PERFORMANCE.md"), os.path.join(SRC, "docs", "CASEFILE.md")]

# Per validation case: its title, reference, criterion and section of docs/VALIDATION.md.
META = {
    "hydrostatic_tank": ("Hydrostatic tank", "ρ0 g (H − z)", "every layer below the top three within 2 %",
                         "hydrostatic-tank"),
    "poiseuille": ("Poiseuille flow", "exact (Morris et al. 1997)", "L∞ error ≤ 2 % of the peak", "poiseuille-flow"),
    "resting_column": ("Water column at rest on repulsive walls", "rest", "bottom row within 0.25 dx for 1 s",
                       "repulsive-walls-against-sphysics2d"),
    "sphysics2d_case1": ("SPHysics2D's Case1 dam break", "SPHysics2D's own run (single precision)",
                         "front within 1 % at every time to 0.68 s", "repulsive-walls-against-sphysics2d"),
    "dambreak_koshizuka": ("Dam break, Koshizuka & Oka (1996)", "experiment; the authors' MPS computation",
                           "MAE ≤ 0.1 in z/L (experiment); ≤ 0.05 (MPS)", "dam-break-koshizuka--oka-1996"),
    "granular_collapse": ("Granular column collapse, a = 0.6", "Lube et al. 2005; Lajeunesse et al. 2005",
                          "run-out 1.2a–1.8a, H∞ 0.95–1.05 h0, stop 2.5–4 t*", "granular-column-collapse"),
    "granular_collapse_dx0.001": ("Granular collapse, dx = 0.001 m", "the same laws",
                                  "the same ranges", "granular-column-collapse"),
    "bingham_channel": ("Bingham channel", "exact Bingham plane Poiseuille", "L∞ error ≤ 3 % of the peak",
                        "bingham-channel"),
    "bingham_channel_30_40": ("Bingham channel, 30 and 40 across", "the same", "the same", "bingham-channel"),
    "still_water_bed": ("Still water over a sand bed", "equilibrium", "bed moves < dx/2; floor pressure within 3 %",
                        "still-water-over-a-sand-bed"),
    "spinewine": ("Spinewine dam break, coarse (CTest)", "Ritter (fixed bed); conservation",
                  "fixed-bed RSM ≤ 0.1; masses to 1e-12; sand ≤ 2 dx above the water", "spinewine-dam-break"),
    "spinewine_dx0.005": ("Spinewine dam break, dx = 0.005 m", "no measured profiles here; conservation",
                          "masses to 1e-12, no escape, sand ≤ 2 dx above the water", "spinewine-dam-break"),
    "granular_incline": ("Granular flow down an incline (μ(I), 22–26°)", "exact Bagnold profile (GDR MiDi 2004)",
                         "L∞ ≤ 5 % of u_s, depth mean within 3 %; at rest below yield (< dx in 100 √(h/g))",
                         "granular-flow-down-an-incline"),
    "standing_wave": ("Standing wave: damping", "linear theory, exp(−2 ν_eff k² t) (Lamb §348)",
                      "decay rate within 30 % of the theory's at H/dx ≥ 10", "standing-wave-damping"),
    "standing_wave_dx0.005": ("Standing wave, dx = 5 mm (H/dx = 20)", "the same", "the same",
                              "standing-wave-damping"),
}


def table(columns, rows):
    out = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def load(name):
    path = os.path.join(RESULTS, name)
    return json.load(open(path)) if os.path.exists(path) else None


def validation_tables(val):
    tables = {}
    rows = []
    for name, (title, ref, crit, anchor) in META.items():
        res = val["cases"].get(name) if val else None
        if res is None:
            rows.append([title, ref, crit, "not measured (`make validate-full`)", "–", f"[§](docs/VALIDATION.md#{anchor})"])
            tables[name] = "not measured yet: `make validate-full`"
            continue
        met = "**yes**" if res["met"] else res.get("met_text", "**no**")
        rows.append([title, ref, crit, res["measured"], met, f"[§](docs/VALIDATION.md#{anchor})"])
        tables[name] = table(res["columns"], res["rows"]) + f"\n\nMeasured on {res['measured_on']}, commit {res['commit']}."
    # the standing wave's long resolution (make validate-full) as a further row of its table
    sw, fine = (val["cases"].get(k) if val else None for k in ("standing_wave", "standing_wave_dx0.005"))
    if sw and fine:
        tables["standing_wave"] = (table(sw["columns"], sw["rows"] + fine["rows"]) + f"\n\nMeasured on "
                                   f"{sw['measured_on']}, commit {sw['commit']}; 5 mm on {fine['measured_on']}, "
                                   f"commit {fine['commit']}.")
    # the collapse at dx = 0.001 m (make validate-full) as a further column of the case's table
    co, cf = (val["cases"].get(k) if val else None for k in ("granular_collapse", "granular_collapse_dx0.001"))
    if co and cf:
        rows_ = [r[:-1] + [f[1], r[-1]] for r, f in zip(co["rows"], cf["rows"])]
        tables["granular_collapse"] = (table(co["columns"][:-1] + [cf["columns"][1], co["columns"][-1]], rows_)
                                       + f"\n\nMeasured on {co['measured_on']}, commit {co['commit']}; dx = 0.001 m "
                                       f"on {cf['measured_on']}, commit {cf['commit']}.")
    rows += wave_status_rows(load("lobovsky.json"), load("wavemaker.json"), load("wavemaker_beach.json"))
    tables["status"] = table(["case", "reference", "criterion", "measured", "met", "details"], rows)
    return tables


def wave_status_rows(lo, wm, beach):
    """The status rows of the cases that tools/lobovsky.py and tools/wavemaker.py measure."""
    rows = []
    if lo:
        r = lo["results"][-1]
        g = r["gauges"]
        ok = g["P1"]["impact_ok"] and all(g[k]["mae_ok"] for k in ("P1", "P3", "P4"))
        rows.append(["Dam break on a wall, Lobovsky et al. (2014)", "measured pressures", "impact ≤ 3 %; mean "
                     "\\|p error\\| ≤ 0.15 ρgH at P1, P3, P4", f"dx = {1000 * r['dx']:g} mm: impact "
                     f"{100 * g['P1']['impact_err']:+.1f} %; " + ", ".join(f"{g[k]['mae']:.2f}" for k in ("P1", "P3", "P4")),
                     "**yes**" if ok else "**no**", "[§](docs/VALIDATION.md#dam-break-on-a-wall-lobovsky-et-al-2014)"])
    if wm:
        r = wm["results"][-1]
        fall = r.get("fall_per_wavelength")
        ok = all(abs(x["error"]) <= 0.05 for x in r["gauges"]) and fall is not None and fall <= 0.02
        rows.append(["Piston wave maker", "Biésel's transfer function", "height within 5 % at 1–2 m; fall ≤ 2 % a wavelength",
                     f"dx = {1000 * r['dx']:g} mm: " + ", ".join(f"{100 * x['error']:+.1f} %" for x in r["gauges"])
                     + ("" if fall is None else f"; fall {100 * fall:.1f} %"),
                     "**yes**" if ok else "**no**", "[§](docs/VALIDATION.md#piston-wave-maker-against-linear-theory)"])
    if beach:
        r = beach["results"][-1]
        ok = all(abs(x["error"]) <= 0.05 for x in r["gauges"]) and r["fall_per_wavelength"] <= 0.02
        rows.append(["DualSPHysics's piston flume with a beach", "target height (2nd-order generation)",
                     "height within 5 % at 1–2 L; fall ≤ 2 % a wavelength",
                     f"dx = {1000 * r['dx']:g} mm: " + ", ".join(f"{100 * x['error']:+.1f} %" for x in r["gauges"])
                     + f"; fall {100 * r['fall_per_wavelength']:.1f} %",
                     "**yes**" if ok else "**no**", "[§](docs/VALIDATION.md#dualsphysicss-piston-flume-with-a-beach)"])
    return rows


def own_date(r):
    """A row re-measured apart from its table (its case changed): its own date and commit."""
    return f" (measured on {r['measured_on']}, commit {r['commit']})" if "commit" in r else ""


def performance_table(full, peers):
    if not full:
        return "not measured yet: `make bench-full`"
    rows = []
    for r in full["results"]:
        peer = peers.get(r["case"])
        if not peer:
            continue
        ratio = peer["wall_s"] / r["wall_s"]
        rows.append([peer["case"] + own_date(r), f"{peer['peer']}: {peer['wall_s']:.0f} s ({peer['threads']} thr.)",
                     f"{r['wall_s']:.1f} s", f"{ratio:.1f}× faster", r["threads"], f"{r['peak_rss_bytes_per_particle']}"])
    return (table(["case", "peer: wall time", "sedsph", "ratio", "sedsph threads", "bytes/particle"], rows)
            + f"\n\nMeasured on {full['measured_on']}, commit {full['commit']}, {full['machine']}.")


def find(results, case, threads):
    return next((r for r in results["results"] if r["case"] == case and r["threads"] == threads), None) \
        if results else None


def targets_table(full, bench, val):
    """The performance targets (the performance issue's) against the current measurements."""
    rows = []

    def row(target, value, ok, source):
        rows.append([target, value if value is not None else "not measured", "–" if ok is None else
                     ("**yes**" if ok else "**no**"), source])

    for th, limit in ((2, 23), (1, 40)):
        r = find(full, "sphysics_case1", th)
        row(f"SPHysics2D Case1 to 1 s, {th} thread{'s' if th > 1 else ''}: ≤ {limit} s",
            r and f"{r['wall_s']:.1f} s", r and r["wall_s"] <= limit, "`make bench-full`")
    r2, r1 = find(full, "dsph_val2d", 2), find(full, "dsph_val2d", 1)
    row("DualSPHysics case to 2 s, 2 threads: ≤ 132 s", r2 and f"{r2['wall_s']:.1f} s", r2 and r2["wall_s"] <= 132,
        "`make bench-full`")
    sp = r1 and r2 and r1["wall_s"] / r2["wall_s"]
    row("its 2-thread speed-up: ≥ 1.8", sp and f"{sp:.2f} ({r1['wall_s']:.1f} / {r2['wall_s']:.1f} s)", sp and sp >= 1.8,
        "`make bench-full`")
    mem = r1 and r2 and max(r1["peak_rss_bytes_per_particle"], r2["peak_rss_bytes_per_particle"])
    row("its peak memory: ≤ 600 bytes per particle", mem and f"{mem}", mem and mem <= 600, "`make bench-full`")
    for th in (1, 2):
        w, sed = find(bench, "cost_water", th), find(bench, "cost_sediment", th)
        q = w and sed and sed["ns_per_particle_step"] / w["ns_per_particle_step"]
        row(f"a sediment particle's step ≤ 1.5× a water particle's, {th} thread{'s' if th > 1 else ''}",
            q and f"{q:.2f}× ({sed['ns_per_particle_step']:.0f} / {w['ns_per_particle_step']:.0f} ns)", q and q <= 1.5,
            "`make bench`")
    g = find(full, "granular_collapse", 2)
    row("granular collapse to rest, dx = 0.002 m, 2 threads: ≤ 60 s", g and f"{g['wall_s']:.1f} s",
        g and g["wall_s"] <= 60, "`make bench-full`")
    sw = val and val["cases"].get("spinewine_dx0.005")
    sw_wall = sw and sw.get("wall_s")
    row("Spinewine dx = 0.005 m to 1 s, 2 threads: ≤ 8 min", sw_wall and f"{sw_wall / 60:.1f} min",
        sw_wall and sw_wall <= 480, "`make validate-full`")
    return table(["target", "measured", "met", "command"], rows) + "".join(
        f"\n\n{name}: measured on {d['measured_on']}, commit {d['commit']}." for name, d in
        (("`make bench-full`", full), ("`make bench`", bench)) if d)


def bench_table(bench):
    if not bench:
        return "not measured yet: `make bench`"
    cases = sorted({r["case"] for r in bench["results"]}, key=[r["case"] for r in bench["results"]].index)
    rows = []
    for c in cases:
        r1, r2 = find(bench, c, 1), find(bench, c, 2)
        rows.append([c + own_date(r1), r1["particles"], r1["steps"], r1["simulated_s"], f"{r1['wall_s']:.1f} / {r2['wall_s']:.1f}",
                     f"{r1['ns_per_particle_step']:.0f} / {r2['ns_per_particle_step']:.0f}",
                     f"{r1['ns_per_pair']:.1f}", f"{r1['peak_rss_bytes_per_particle']}"])
    return (table(["case", "particles", "steps", "simulated (s)", "wall (s), 1 / 2 threads",
                   "ns per particle per step, 1 / 2", "ns per pair (1)", "bytes/particle (1)"], rows)
            + f"\n\nMeasured on {bench['measured_on']}, commit {bench['commit']}, {bench['machine']}.")


def options_table(opts):
    if not opts:
        return "not measured yet: `make bench`"
    rows = [[r["option"] + (f" (measured on {r['measured_on']}, commit {r['commit']})" if "commit" in r else ""),
             f"{r['per_step']:.3f}×", f"{r['wall']:.3f}×"] for r in opts["results"]]
    return (table(["option (against the base run)", "cost per particle-step", "wall time to the same end"], rows)
            + f"\n\nMedians of {opts['results'][0]['rounds']} interleaved rounds; measured on {opts['measured_on']}, "
              f"commit {opts['commit']}.")


def shared_cores_table(sc):
    if not sc:
        return "not measured yet: `make bench`"
    rows = [[r["load"], f"{r['default_s']:.2f} s", f"{r['reference']}: {r['reference_s']:.2f} s", f"{r['ratio']:.2f}"]
            for r in sc["results"]]
    return (table(["other load", "default threads", "reference", "default / reference"], rows)
            + f"\n\n{sc['case']}, medians of {sc['rounds']} interleaved rounds on {sc['cpus']} CPUs; measured on "
              f"{sc['measured_on']}, commit {sc['commit']}.")


def approximations_table(ap):
    if not ap:
        return "not measured yet: `make validate-full`"
    rows = []
    for r in ap["results"]:
        if "front_change" in r:
            rows.append([r["case"], r["variant"], "–", "–", f"front: {100 * r['front_change']:.2f} % of its travel"])
        else:
            rows.append([r["case"], r["variant"],
                         f"{100 * r['rsm_water_t0.5']:.1f} % / {100 * r['rsm_bed_t0.5']:.1f} %",
                         f"{100 * r['rsm_water_t1']:.1f} % / {100 * r['rsm_bed_t1']:.1f} %",
                         f"eroded volume {100 * r['eroded_change']:+.1f} %"])
    return (table(["case", "against the exact scheme", "RSM water / bed, 0.5 s", "RSM water / bed, 1 s", "also"], rows)
            + f"\n\nMeasured on {ap['measured_on']}, commit {ap['commit']}.")


def collapse_aspect_table(ca):
    if not ca:
        return "not measured yet: `tools/collapse_aspect.py` (docs/VALIDATION.md)"
    names = {"paper": "HBP–Mohr–Coulomb (paper)", "mu_i": "μ(I)", "paper_repulsive": "HBP–Mohr–Coulomb, repulsive walls",
             "mu_i_repulsive": "μ(I), repulsive walls"}

    def laws(a):  # the run-out band λa, λ = 1.0–1.8, continued as a^(2/3) from a = 3 (1.2–1.8 there);
        # H∞ = h0 below a = 0.8, 0.8^(2/3) a^(1/3) l0 above (docs/VALIDATION.md)
        lo, hi = (1.0 * a, 1.8 * a) if a <= 2 else (1.2 * 3 ** (1 / 3) * a ** (2 / 3), 1.8 * 3 ** (1 / 3) * a ** (2 / 3))
        return lo, hi, (a if a <= 0.8 else 0.8 ** (2 / 3) * a ** (1 / 3))

    def cell(r):  # run-out / a; H∞/l0; the front's stop (or the run's end while it still moved); ✓/✗
        if r is None:
            return "–"
        more = "> " if r.get("escaped") else ""
        stop = ("off the floor" if r.get("escaped") else
                f"{r['t_stop_tstar']:.1f}" + ("+" if r["end_tstar"] >= 9.9 and r["t_stop_tstar"] >= r["end_tstar"] - 0.5 else ""))
        lo, hi, hl = laws(r["a"])
        marks = ["✓" if ok else "✗" for ok in (not r.get("escaped") and 0.8 * lo <= r["runout"] <= 1.2 * hi,
                                                 abs(r["H_over_l0"] / hl - 1) <= 0.15,
                                                 not r.get("escaped") and 2 <= r["t_stop_tstar"] <= 4)]
        return f"{more}{r['runout'] / r['a']:.2f}a; {r['H_over_l0']:.2f}; {stop} {''.join(marks)}"

    rows = []
    for model in ("paper", "mu_i"):
        for a in sorted({r["a"] for r in ca["rows"] if r["model"] == model}):
            by_dx = {r["dx"]: r for r in ca["rows"] if r["model"] == model and r["a"] == a}
            rows.append([names[model], f"{a:g}", cell(by_dx.get(0.004)), cell(by_dx.get(0.002))])
    repulsive = [f"{names[m]}: " + ", ".join(f"a = {r['a']:g} {cell(r)}" for r in sorted(
        (r for r in ca["rows"] if r["model"] == m), key=lambda r: r["a"])) for m in ("paper_repulsive", "mu_i_repulsive")
        if any(r["model"] == m for r in ca["rows"])]
    fits = [f"{names[k.split()[0]]} {k.split()[1]}: run-out ∝ "
            f"a^{v['runout_exponent_a_ge_3'][0]:.2f} (a ≥ 3), H∞/l0 ∝ a^{v['height_exponent_a_ge_1'][0]:.2f} (a ≥ 1)"
            for k, v in ca["fits"].items() if v["runout_exponent_a_ge_3"][0] == v["runout_exponent_a_ge_3"][0]]
    return (table(["model", "a", "dx = 0.004 m: (L∞ − l0)/l0; H∞/l0; stop (t*)", "dx = 0.002 m"], rows)
            + "\n\n✓/✗: run-out within 20 % of the band, H∞ within 15 % of the law, stop in 2–4 t*. “+”: still moving "
              "at 10 t*, when the run ended; “>”: the front left the floor. "
            + ("The paper's repulsive walls, dx = 0.004 m: " + "; ".join(repulsive) + ". " if repulsive else "")
            + "Fitted exponents: " + "; ".join(fits) + f". Measured on {ca['measured_on']}, commit {ca['commit']}.")


def rondon_table(ro):
    if not ro:
        return "not measured yet: `tools/rondon.py` (the command below)"
    rows = [[r["column"], f"{r['until_s']:.2f} s", f"{r['computed_length_end_cm']:.1f} cm",
             f"{r['measured_length_at_end_cm']:.1f} cm", f"{r['mean_abs_cm']:.2f} cm ({100 * r['mean_rel']:.0f} %)",
             f"{r['max_abs_cm']:.2f} cm ({100 * r['max_rel']:.0f} %)"] for r in ro["results"]]
    return (table(["column", "run to", "deposit length at the end", "measured then",
                   "mean error (of the measured run-out)", "largest error"], rows)
            + f"\n\nMeasured on {ro['measured_on']}, commit {ro['commit']}.")


def rondon_pore_table(ro):
    if not ro:
        return "not measured yet: `tools/rondon.py` (the command below)"
    pct = lambda v: f"{100 * v:+.0f} %"  # noqa: E731
    rows = []
    for r in ro["results"]:
        rows.append([r["column"], f"{r['computed_runout_cm']:.1f} cm", f"{r['measured_runout_cm']:.1f} cm",
                     pct(r["runout_rel_err"]), f"{r['t90_s']:.2f} s", f"{r['measured_t90_s']:.2f} s",
                     pct(r["t90_rel_err"]), f"{r['pe_base_extreme_pa']:+.0f} Pa",
                     f"{r['mean_abs_cm']:.2f} cm ({100 * r['mean_rel']:.0f} %)"])
    r = ro["results"][-1]
    ratio = (f"loose/dense run-out ratio {r['ratio_loose_dense']:.2f}, measured {r['measured_ratio_loose_dense']:.2f} "
             f"({pct(r['ratio_loose_dense'] / r['measured_ratio_loose_dense'] - 1)}; criterion 20 %).")
    out = table(["column", "final run-out", "measured", "error (≤ 20 %)", "90 % of it at", "measured",
                 "error (≤ 30 %)", "base p_e, extreme to then", "mean front error (of the run-out)"], rows)
    conv = [[f"{c['dx']:g} m", f"{c['dense_runout_cm']:.1f} cm", f"{c['dense_t90_s']:.2f} s",
             f"{c['loose_runout_cm']:.1f} cm", f"{c['loose_t90_s']:.2f} s", f"{c['ratio_loose_dense']:.2f}"]
            for c in ro.get("convergence", [])]
    if conv:
        out += "\n\n" + table(["dx", "dense run-out", "its 90 % time", "loose run-out", "its 90 % time",
                                "ratio"], conv)
    return out + f"\n\n{ratio}\n\nMeasured on {ro['measured_on']}, commit {ro['commit']}."


def lobovsky_table(lo):
    if not lo:
        return "not measured yet: `tools/lobovsky.py` (the command below)"
    rows = []
    for r in lo["results"]:
        g = r["gauges"]
        p1 = g["P1"]
        rows.append([f"{1000 * r['dx']:g} mm", f"{p1['impact']:.3f} ({100 * p1['impact_err']:+.1f} %)"]
                    + [f"{g[k]['mae']:.3f} ({g[k]['bias']:+.3f})" for k in ("P1", "P3", "P4")]
                    + [" / ".join(f"{g[k]['peak']:.1f}" for k in ("P1", "P3", "P4"))]
                    + [" / ".join(f"{g[k]['noise']:.2f}" if "noise" in g[k] else "–" for k in ("P1", "P3", "P4"))])
    g = lo["results"][0]["gauges"]
    return (table(["dx", "impact at P1, t√(g/H) (≤ 3 %)", "P1: mean \\|error\\| (mean error)", "P3", "P4",
                   "peaks P1 / P3 / P4", "noise P1 / P3 / P4"], rows)
            + f"\n\nMeasured: impact at {g['P1']['measured_impact']:.3f}; peaks "
            + " / ".join(f"{g[k]['measured_peak']:.2f}" for k in ("P1", "P3", "P4"))
            + f". Errors in ρgH over t√(g/H) = {lo['window'][0]:g}–{lo['window'][1]:g} (criterion ≤ 0.15); noise: the RMS of p "
            + "less its 10 ms running mean there. "
            + f"Measured on {lo['measured_on']}, commit {lo['commit']}.")


def wavemaker_table(wm, command="`tools/wavemaker.py` (the command below)"):
    if not wm:
        return f"not measured yet: {command}"
    rows = []
    for r in wm["results"]:
        fall = r.get("fall_per_wavelength")
        rows.append([f"{1000 * r['dx']:g} mm"]
                    + [f"{1000 * g['height_m']:.1f} mm ({100 * g['error']:+.1f} %, {g['waves']} wave{'s' if g['waves'] != 1 else ''})"
                       for g in r["gauges"]] + ["–" if fall is None else f"{100 * fall:.1f} %"])
    r = wm["results"][-1]
    window = r.get("window_s") or wm["window_s"]
    return (table(["dx"] + [f"{g['name']}, x = {g['x']:g} m" for g in r["gauges"]]
                  + [f"fall {r['gauges'][0]['name']}→{r['gauges'][-1]['name']} a wavelength (≤ 2 %)"], rows)
            + f"\n\nBiesel: H = {1000 * r['theory_height_m']:.1f} mm (kh = {r['kh']:.3f}, L = {r['wavelength_m']:.2f} m); "
            + f"waves within t = {window[0]:g}–{window[1]:g} s; criterion 5 %. "
            + f"Measured on {wm['measured_on']}, commit {wm['commit']}.")


def standing_wave_study_table(sw):
    if not sw:
        return "not measured yet: `tools/standing_wave.py study` (the commands above)"
    rows = [[r["label"], f"{r['rate_per_s']:.4f} ({100 * r['loss_per_period']:.1f} %)",
             f"{r['theory_rate_per_s']:.4f}", f"{r['ratio']:.2f}" if r["theory_rate_per_s"] > 1e-3 else "– (ν alone)",
             f"{r['us_per_particle_step']:.2f}" if "us_per_particle_step" in r else "–"]
            for r in sw["results"]]
    return (table(["run (dx = 20 mm)", "decay, 1/s (a period)", "theory 2ν_eff k²", "ratio",
                   "µs per particle-step"], rows)
            + f"\n\nSingle runs on one thread, two more jobs on the two cores. Measured on {sw['measured_on']}, "
            + f"commit {sw['commit']}.")


def profile_table(full, case):
    r1, r2 = find(full, case, 1), find(full, case, 2)
    if not (r1 and r2):
        return "not measured yet: `make bench-full`"
    parts = [("neighbour search (cell sort, Verlet lists)", "neighbours"),
             ("rate evaluation (EOS, gradient and force passes)", "rates"),
             ("integration, checks and the implicit solve", "integration"), ("output and other", "output")]
    rows = [[label, f"{r1['time_share_percent'][k]:.1f} %", f"{r2['time_share_percent'][k]:.1f} %"] for label, k in parts]
    rows.append(["wall time", f"{r1['wall_s']:.1f} s", f"{r2['wall_s']:.1f} s"])
    rows.append(["pairs per evaluation; ns per pair", f"{r1['pairs_per_evaluation']}; {r1['ns_per_pair']:.2f}",
                 f"{r2['pairs_per_evaluation']}; {r2['ns_per_pair']:.2f}"])
    return table(["part of the step (performance.json)", "1 thread", "2 threads"], rows)


def generated():
    val = load("validation.json")
    tables = validation_tables(val)
    peers = json.load(open(os.path.join(SRC, "bench", "peers.json")))
    full, bench = load("bench_full.json"), load("bench.json")
    tables["performance"] = performance_table(full, peers)
    tables["targets"] = targets_table(full, bench, val)
    tables["bench"] = bench_table(bench)
    tables["options"] = options_table(load("options.json"))
    tables["shared_cores"] = shared_cores_table(load("shared_cores.json"))
    tables["approximations"] = approximations_table(load("approximations.json"))
    tables["collapse_aspect"] = collapse_aspect_table(load("collapse_aspect.json"))
    tables["rondon"] = rondon_table(load("rondon.json"))
    tables["rondon_pore_pressure"] = rondon_pore_table(load("rondon_pore_pressure.json"))
    tables["lobovsky"] = lobovsky_table(load("lobovsky.json"))
    tables["wavemaker"] = wavemaker_table(load("wavemaker.json"))
    tables["wavemaker_beach"] = wavemaker_table(load("wavemaker_beach.json"), "`tools/wavemaker.py compare` (the command below)")
    tables["standing_wave_study"] = standing_wave_study_table(load("standing_wave_study.json"))
    for case in ("sphysics_case1", "dsph_val2d"):
        tables[f"profile_{case}"] = profile_table(full, case)
    return tables


def main():
    check = "--check" in sys.argv[1:]
    tables = generated()
    stale = []
    for path in DOCS:
        text = open(path).read()

        def fill(m):
            name = m.group(1)
            if name not in tables:
                stale.append(f"{os.path.relpath(path, SRC)}: no results for table '{name}'")
                return m.group(0)
            body = tables[name]
            if name == "status" and not path.endswith("README.md"):
                body = body.replace("(docs/VALIDATION.md#", "(#")
            return f"<!-- table:{name} -->\n{body}\n<!-- /table:{name} -->"

        new = re.sub(r"<!-- table:([\w.]+) -->\n.*?<!-- /table:\1 -->", fill, text, flags=re.S)
        if new != text:
            stale.append(os.path.relpath(path, SRC))
            if not check:
                open(path + ".tmp", "w").write(new)
                os.replace(path + ".tmp", path)
    if check:
        for s in stale:
            print(f"doc_tables: {s} differs from docs/results (run /usr/bin/python3 tools/doc_tables.py)")
        print("doc tables: " + ("stale" if stale else "every table matches its results file"))
        sys.exit(1 if stale else 0)
    for s in stale:
        print(f"rewrote tables in {s}")


if __name__ == "__main__":
    main()
