#!/usr/bin/env python3
"""Writes docs/tradeoff.md and docs/tradeoff.svg from the JSON that scripts/tradeoff.sh collects:
the accuracy report (tools/accuracy_report) and Google Benchmark runs of llvmpipe (peer_bench, at
1 and 2 llvmpipe threads, and once with glibc's default malloc) and of illum (trade_bench).
Standard library only; the SVG is written by hand."""

import argparse
import html
import json
import math
import os
import platform
import re
import sys

# illum interpolator -> the llvmpipe mode doing the same kind of work
PEER_OF = {"flat": "gl_flat", "gouraud": "gl_smooth", "phong": "glsl_blinn_phong"}


def load(path):
    if not path or not os.path.exists(path) or os.path.getsize(path) == 0:
        return None
    with open(path) as f:
        return json.load(f)


def bench_times(doc):
    """name -> (ms/frame, pixels/s), the median over repetitions when present."""
    out = {}
    if not doc:
        return out
    rows = doc.get("benchmarks", [])
    has_median = any(r.get("aggregate_name") == "median" for r in rows)
    for r in rows:
        if has_median and r.get("aggregate_name") != "median":
            continue
        if r.get("error_occurred"):
            continue
        name = r.get("run_name", r["name"])
        if name.endswith("/real_time"):
            name = name[: -len("/real_time")]
        ms = r.get("ms_per_frame")
        if ms is None:
            unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[r.get("time_unit", "ns")]
            ms = r["real_time"] * unit
        out[name] = (ms, r.get("pixels_per_s"))
    return out


def parse_name(name):
    """'peer/1920x1080/uv20k/dir1/gl_smooth' -> (system, resolution, tessellation, lights, config)."""
    parts = name.split("/")
    if len(parts) != 5:
        return None
    return tuple(parts)


def config_threads(config):
    """Threads an illum configuration runs on: its `_t<N>` suffix, else 1."""
    m = re.search(r"_t(\d+)$", config)
    return int(m.group(1)) if m else 1


VARIANT_SUFFIXES = ("_simd", "_half", "_t2")


def base_config(config):
    """The scalar, sequential, float-storage configuration a variant derives from."""
    for suffix in ("_t2", "_half", "_simd"):
        if config.endswith(suffix):
            config = config[: -len(suffix)]
    return config


def full_hd_rows(times):
    """(name, resolution, tessellation, lights, config) of the 1920x1080 benchmarks, sorted by name."""
    for name in sorted(times):
        p = parse_name(name)
        if p and p[1] == "1920x1080":
            yield (name,) + p[1:]


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}g}"


def fmt_psnr(x):
    """PSNR in dB; the accuracy tool writes 999 for identical images."""
    if x is not None and x >= 999:
        return "inf (identical)"
    return fmt(x)


def accuracy_index(acc):
    """(config, tessellation, lights, variant, region) -> record."""
    idx = {}
    if not acc:
        return idx
    for r in acc["records"]:
        idx[(r["config"], r["tessellation"], r["lights"], r["variant"], r["region"])] = r
    return idx


# ---------------------------------------------------------------- SVG

def pareto(points):
    """Points (t, e, label) not dominated (no other point both faster-or-equal and more accurate-or-equal)."""
    front = []
    best = float("inf")
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        # a point joins the front only if it is more accurate by more than 1% (ties in error
        # between configurations that compute the same image are not progress)
        if p[1] < best * 0.99:
            front.append(p)
            best = p[1]
    return front


def svg_panel(points, x0, y0, w, h, title):
    """One log-log scatter panel: x = ms/frame, y = RMSE in 8-bit levels (floored at 0.01)."""
    out = []
    if not points:
        out.append(f'<text x="{x0 + w / 2}" y="{y0 + h / 2}" text-anchor="middle">no data</text>')
        return out
    floor = 0.01
    xs = [p[0] for p in points]
    ys = [max(p[1], floor) for p in points]
    lx0, lx1 = math.floor(math.log10(min(xs)) * 2) / 2, math.ceil(math.log10(max(xs)) * 2) / 2
    ly0, ly1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    if lx1 - lx0 < 0.5:
        lx1 = lx0 + 0.5
    if ly1 - ly0 < 1:
        ly1 = ly0 + 1
    ml, mr, mt, mb = 60, 20, 30, 45
    pw, ph = w - ml - mr, h - mt - mb

    def X(t):
        return x0 + ml + (math.log10(t) - lx0) / (lx1 - lx0) * pw

    def Y(e):
        return y0 + mt + (ly1 - math.log10(max(e, floor))) / (ly1 - ly0) * ph

    out.append(f'<rect x="{x0 + ml}" y="{y0 + mt}" width="{pw}" height="{ph}" fill="#fafafa" stroke="#888"/>')
    out.append(f'<text x="{x0 + w / 2}" y="{y0 + 18}" text-anchor="middle" font-weight="bold">{html.escape(title)}</text>')
    # grid and ticks
    k = lx0
    while k <= lx1 + 1e-9:
        for m in (1, 2, 5):
            v = m * 10 ** math.floor(k)
            if math.log10(v) < lx0 - 1e-9 or math.log10(v) > lx1 + 1e-9:
                continue
            xx = X(v)
            out.append(f'<line x1="{xx:.1f}" y1="{y0 + mt}" x2="{xx:.1f}" y2="{y0 + mt + ph}" stroke="#ddd"/>')
            out.append(f'<text x="{xx:.1f}" y="{y0 + mt + ph + 15}" text-anchor="middle" font-size="10">{v:g}</text>')
        k = math.floor(k) + 1
    for k in range(int(ly0), int(ly1) + 1):
        yy = Y(10 ** k)
        out.append(f'<line x1="{x0 + ml}" y1="{yy:.1f}" x2="{x0 + ml + pw}" y2="{yy:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{x0 + ml - 5}" y="{yy + 3:.1f}" text-anchor="end" font-size="10">{10 ** k:g}</text>')
    out.append(f'<text x="{x0 + ml + pw / 2}" y="{y0 + h - 8}" text-anchor="middle" font-size="11">'
               'time per frame (ms, log)</text>')
    out.append(f'<text x="{x0 + 14}" y="{y0 + mt + ph / 2}" text-anchor="middle" font-size="11" '
               f'transform="rotate(-90 {x0 + 14} {y0 + mt + ph / 2})">RMSE, 8-bit levels (log)</text>')
    front = pareto(points)
    if len(front) > 1:
        d = []
        for i, p in enumerate(front):
            if i == 0:
                d.append(f"M{X(p[0]):.1f},{Y(p[1]):.1f}")
            else:
                d.append(f"H{X(p[0]):.1f}V{Y(p[1]):.1f}")
        out.append(f'<path d="{" ".join(d)}" fill="none" stroke="#d62728" stroke-width="1.5" stroke-dasharray="5,3"/>')
    on_front = {id(p) for p in front}
    placed = []  # label boxes already drawn: (x0, y0, x1, y1)

    def free(box):
        return all(box[2] < b[0] or box[0] > b[2] or box[3] < b[1] or box[1] > b[3] for b in placed)

    marks = [(X(p[0]), Y(p[1])) for p in points]
    for p, (xx, yy) in zip(points, marks):
        colour = "#1f77b4" if p[3] == "illum" else "#2ca02c"
        shape = (f'<circle cx="{xx:.1f}" cy="{yy:.1f}" r="4" fill="{colour}"/>' if p[3] == "illum" else
                 f'<rect x="{xx - 4:.1f}" y="{yy - 4:.1f}" width="8" height="8" fill="{colour}"/>')
        out.append(shape)
        if id(p) in on_front:
            out.append(f'<circle cx="{xx:.1f}" cy="{yy:.1f}" r="7" fill="none" stroke="#d62728"/>')
        placed.append((xx - 5, yy - 5, xx + 5, yy + 5))
    # labels: the first free spot among candidate offsets around the mark (with a leader line
    # when it had to move away), so clustered configurations stay readable
    candidates = [(6, -6), (6, 12), (-6, -6), (-6, 12)] + [(dx, dy) for r in (20, 32, 44, 56, 68, 80)
                                                              for dx, dy in ((8, -r), (8, r), (-8, -r), (-8, r))]
    for p, (xx, yy) in zip(points, marks):
        label = p[2]
        tw, th = 5.2 * len(label), 10
        for dx, dy in candidates:
            right = dx > 0
            lx0 = xx + dx if right else xx + dx - tw
            box = (lx0, yy + dy - th + 2, lx0 + tw, yy + dy + 2)
            inside = box[0] >= x0 + ml and box[2] <= x0 + ml + pw and box[1] >= y0 + mt and box[3] <= y0 + mt + ph
            if inside and free(box):
                break
        placed.append(box)
        anchor = "start" if right else "end"
        tx = xx + dx
        if abs(dy) > 12:
            out.append(f'<line x1="{xx:.1f}" y1="{yy:.1f}" x2="{tx:.1f}" y2="{yy + dy - 3:.1f}" stroke="#999" stroke-width="0.6"/>')
        out.append(f'<text x="{tx:.1f}" y="{yy + dy:.1f}" font-size="9" text-anchor="{anchor}">{html.escape(label)}</text>')
    return out


def write_svg(path, panels):
    w, h = 620, 460
    total_w = w * len(panels)
    lines = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{total_w}" height="{h + 30}" '
             f'viewBox="0 0 {total_w} {h + 30}" font-family="sans-serif" font-size="12">',
             f'<rect width="{total_w}" height="{h + 30}" fill="white"/>']
    for i, (title, points) in enumerate(panels):
        lines += svg_panel(points, i * w, 0, w, h, title)
    lines.append(f'<rect x="70" y="{h + 8}" width="8" height="8" fill="#2ca02c"/>'
                 f'<text x="82" y="{h + 16}" font-size="11">llvmpipe (LP_NUM_THREADS=1)</text>')
    lines.append(f'<circle cx="284" cy="{h + 12}" r="4" fill="#1f77b4"/>'
                 f'<text x="292" y="{h + 16}" font-size="11">illum (one thread)</text>')
    lines.append(f'<line x1="410" y1="{h + 12}" x2="440" y2="{h + 12}" stroke="#d62728" stroke-dasharray="5,3"/>'
                 f'<text x="445" y="{h + 16}" font-size="11">Pareto front (circled: on it)</text>')
    lines.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


# ---------------------------------------------------------------- markdown

def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--accuracy", required=True)
    ap.add_argument("--peer1", required=True, help="peer_bench JSON, LP_NUM_THREADS=1")
    ap.add_argument("--peer2", required=True, help="peer_bench JSON, LP_NUM_THREADS=2")
    ap.add_argument("--peer-default-malloc", help="peer_bench JSON with glibc's default malloc (2 threads)")
    ap.add_argument("--illum", help="trade_bench JSON")
    ap.add_argument("--compiler", default="unknown")
    ap.add_argument("--command", default="scripts/tradeoff.sh")
    ap.add_argument("--revision", default=None, help="source revision the binaries were built from")
    ap.add_argument("--load", default=None, help="load average during the run, for the record")
    ap.add_argument("--out-md", required=True)
    ap.add_argument("--out-svg", required=True)
    a = ap.parse_args()

    acc = load(a.accuracy)
    idx = accuracy_index(acc)
    peer1_doc, peer2_doc = load(a.peer1), load(a.peer2)
    peer1, peer2 = bench_times(peer1_doc), bench_times(peer2_doc)
    peer_default = bench_times(load(a.peer_default_malloc))
    illum_doc = load(a.illum)
    illum = bench_times(illum_doc)
    ctx = (peer2_doc or peer1_doc or {}).get("context", {})

    def acc_of(config, tess, lights):
        return idx.get((config, tess, lights, "base", "all"))

    md = []
    md.append("# Speed / accuracy trade-off: illum vs Mesa llvmpipe\n")
    md.append(f"Generated by `{a.command}` (do not edit by hand).\n")
    md.append("## Machine\n")
    md.append(f"- CPU: {cpu_model()} ({ctx.get('num_cpus', os.cpu_count())} logical CPUs visible"
              f", {ctx.get('mhz_per_cpu', '?')} MHz reported), possibly shared with other jobs: timings are "
              "medians of 3 repetitions; on a loaded machine (see the load below) two runs of this script differed "
              "by up to 2x on single rows, so read the ratios as rough and rerun on an idle machine for figures "
              "to quote")
    md.append(f"- Compiler: {a.compiler}")
    if a.revision:
        md.append(f"- Source: {a.revision}")
    if a.load:
        md.append(f"- Machine load: {a.load} (with {ctx.get('num_cpus', os.cpu_count())} CPUs, a load above that "
                  "means the benchmarks shared the cores with other work and the times are inflated)")
    md.append(f"- Peer: {ctx.get('gl_renderer', 'llvmpipe')} through OSMesa; `MESA_SHADER_CACHE_DISABLE=true`; "
              f"malloc: {ctx.get('malloc', '?')} (see below)")
    if acc:
        md.append(f"- Accuracy images: {acc['width']}x{acc['height']}")
    md.append("")
    md.append("## Method\n")
    md.append("- Scene (`bench/peer.hpp`): UV sphere of radius 1 at (0, 0, -3) in eye space, "
              "glm::perspective(45 deg, W/H, 0.5, 10), back faces culled, depth test LESS; material "
              "k_a (0.2, 0.15, 0.1), k_d (0.7, 0.45, 0.25), k_s 0.5, n = 32; scene ambient 0.2, infinite viewer. "
              "Lights: `dir1` one directional light, `point1` one attenuated point light, "
              "`mix8` four directional + four point lights of different colours.")
    md.append("- Frame = clear + draw + finish. llvmpipe: glClear + glDrawElements (VBO uploaded once) + glFinish, "
              "the first frame (shader compile, JIT) excluded. With OSMesa every glFinish also copies the colour "
              "buffer into the user's buffer: the `clear_only` rows measure clear + that copy.")
    md.append("- llvmpipe reads `LP_NUM_THREADS` once, when the first context is created, so `peer_bench` runs "
              "once per thread count (1 and 2).")
    md.append("- glibc malloc: llvmpipe frees its per-frame scratch memory every frame; with glibc's default "
              "thresholds that memory goes back to the kernel and is faulted in again next frame. The fair peer "
              "runs with `mallopt(M_TRIM_THRESHOLD, 1 GiB)` and `mallopt(M_MMAP_THRESHOLD, 32 MiB)` (set in "
              "`peer_bench`'s main); the cost of the defaults is shown separately.")
    md.append("- Error: reference = the TRUE sphere ray-cast through every pixel centre and shaded per pixel "
              "in double (Blinn-Phong, exact pow and sqrt; `illum::ray_cast`), 8-bit = clamp then round. "
              "Figures over the pixels both images cover: max |error| and RMSE in 8-bit levels, PSNR (peak 255), "
              "fraction of pixels with any 8-bit channel different; HDR figures (peak 1) only for renderers that "
              "keep HDR values (illum with keep_hdr; llvmpipe clamps). Silhouette pixels covered by only one "
              "image are counted separately, not in the error.")
    md.append("")

    # ---------------- summary: illum (float, exact math) against the peer mode doing the same work
    scenes = sorted({tuple(n.split("/")[1:4]) for n in illum if parse_name(n)})
    if scenes and (peer1 or peer2):
        md.append("## Summary: illum / llvmpipe time ratio per scene\n")
        md.append("illum's float exact-math renderer (one thread) divided by llvmpipe doing the same work "
                  "(flat: GL_FLAT, gouraud: GL_SMOOTH, phong: the GLSL per-pixel program), at 1 / 2 llvmpipe "
                  "threads. Below 1: illum is faster.\n")
        md.append("| resolution | mesh | lights | flat | gouraud | phong |")
        md.append("|---|---|---|---|---|---|")
        for res, tess, lights in scenes:
            cells = []
            for interp in ("flat", "gouraud", "phong"):
                mine = illum.get(f"illum/{res}/{tess}/{lights}/{interp}_float_exact")
                pn = f"peer/{res}/{tess}/{lights}/{PEER_OF[interp]}"
                if not mine or (pn not in peer1 and pn not in peer2):
                    cells.append("-")
                    continue
                r1 = fmt(mine[0] / peer1[pn][0]) if pn in peer1 else "-"
                r2 = fmt(mine[0] / peer2[pn][0]) if pn in peer2 else "-"
                cells.append(f"{r1} / {r2}")
            md.append(f"| {res} | {tess} | {lights} | " + " | ".join(cells) + " |")
        md.append("")
        # math policies: speed-up and accuracy cost against exact math, same interpolator and scene
        md.append("Math policies against exact math (float, same interpolator; 1920x1080; time ratio < 1 is a "
                  "speed-up; RMSE in 8-bit levels from the accuracy report):\n")
        md.append("| mesh | lights | configuration | time / exact | RMSE | RMSE of exact |")
        md.append("|---|---|---|---|---|---|")
        for name, res, tess, lights, config in full_hd_rows(illum):
            parts = config.split("_")
            if len(parts) < 3 or parts[1] != "float" or parts[2] in ("exact", "gl") or base_config(config) != config:
                continue
            exact = illum.get(f"illum/{res}/{tess}/{lights}/{parts[0]}_float_exact")
            if not exact:
                continue
            r = acc_of(config, tess, lights)
            re_ = acc_of(f"{parts[0]}_float_exact", tess, lights)
            md.append(f"| {tess} | {lights} | {config} | {fmt(illum[name][0] / exact[0])} | "
                      f"{fmt(r['rmse_8bit']) if r else '-'} | {fmt(re_['rmse_8bit']) if re_ else '-'} |")
        md.append("")
        # execution and storage variants: SIMD fragments, two threads over tiles, half storage
        md.append("Execution and storage variants against the same configuration scalar, on one thread, with float "
                  "storage (1920x1080; `_simd`: simd_fragments<> with this machine's lanes, `_t2`: tiled_execution on "
                  "2 threads, `_half`: the HDR frame stored as rgb<half>, conversion included; llvmpipe ratio at the "
                  "same thread count):\n")
        md.append("| mesh | lights | configuration | threads | ms/frame | time / base | RMSE | RMSE of base | "
                  "RMSE HDR | RMSE HDR of base | ratio vs llvmpipe |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for name, res, tess, lights, config in full_hd_rows(illum):
            base = base_config(config)
            if base == config:
                continue
            b = illum.get(f"illum/{res}/{tess}/{lights}/{base}")
            r, rb = acc_of(config, tess, lights), acc_of(base, tess, lights)
            threads = config_threads(config)
            peer = peer2 if threads == 2 else peer1
            pn = f"peer/{res}/{tess}/{lights}/{PEER_OF.get(config.split('_')[0], '')}"
            ratio = illum[name][0] / peer[pn][0] if pn in peer else None
            md.append(f"| {tess} | {lights} | {config} | {threads} | {fmt(illum[name][0])} | "
                      f"{fmt(illum[name][0] / b[0]) if b else '-'} | {fmt(r['rmse_8bit']) if r else '-'} | "
                      f"{fmt(rb['rmse_8bit']) if rb else '-'} | {fmt(r['rmse_hdr']) if r else '-'} | "
                      f"{fmt(rb['rmse_hdr']) if rb else '-'} | {fmt(ratio)} |")
        md.append("")

    # ---------------- main table
    rows = []
    names = sorted(set(peer1) | set(peer2) | set(illum))
    for name in names:
        p = parse_name(name)
        if not p:
            continue
        system, res, tess, lights, config = p
        rows.append((res, tess, lights, system, config, name))
    md.append("## Frames: time and error per configuration\n")
    md.append("ms/frame (median). `ratio` = illum's time / llvmpipe's time for the llvmpipe mode doing the same "
              "work (flat <-> gl_flat, gouraud <-> gl_smooth, phong <-> glsl_blinn_phong) at 1 and at 2 llvmpipe "
              "threads; below 1 illum is faster. illum's `_t2` configurations run on 2 threads (their time is in "
              "the 2-thread column and compared with llvmpipe at 2 threads only), all others on one. Error columns from the accuracy report (same tessellation and "
              "lights; images at the accuracy resolution).\n")
    md.append("| resolution | mesh | lights | renderer | configuration | ms/frame (1 thr) | ms/frame (2 thr) | "
              "Mpixel/s | max err (8-bit) | RMSE (8-bit) | PSNR dB | differing px | RMSE (HDR) | ratio vs 1 thr | ratio vs 2 thr |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for res, tess, lights, system, config, name in sorted(rows, key=lambda r: (r[0], r[1], r[2], r[3] != "peer", r[4])):
        if system == "peer":
            t1 = peer1.get(name, (None, None))[0]
            t2 = peer2.get(name, (None, None))[0]
            pix = (peer2.get(name) or peer1.get(name) or (None, None))[1]
            label = "llvmpipe"
            interp = None
        else:
            threads = config_threads(config)
            t1 = illum[name][0] if threads == 1 else None
            t2 = illum[name][0] if threads == 2 else None
            pix = illum[name][1]
            label = "illum"
            interp = config.split("_")[0]
        r = acc_of(config, tess, lights)
        ratio1 = ratio2 = None
        if system != "peer" and interp in PEER_OF:
            pn = f"peer/{res}/{tess}/{lights}/{PEER_OF[interp]}"
            mine = t1 if t1 is not None else t2
            if pn in peer1 and t1 is not None:
                ratio1 = t1 / peer1[pn][0]
            if pn in peer2:
                ratio2 = mine / peer2[pn][0]
        if system == "peer" or t2 is not None:
            t2_cell = fmt(t2)
        else:
            t2_cell = "(1 thread)"
        t1_cell = fmt(t1) if t1 is not None else "(2 threads)"
        md.append(f"| {res} | {tess} | {lights} | {label} | {config} | {t1_cell} | {t2_cell} | "
                  f"{fmt(pix / 1e6 if pix else None)} | "
                  f"{fmt(r['max_abs_8bit']) if r else '-'} | {fmt(r['rmse_8bit']) if r else '-'} | "
                  f"{fmt_psnr(r['psnr_8bit']) if r else '-'} | {fmt(r['differing']) if r else '-'} | "
                  f"{fmt(r['rmse_hdr']) if r else '-'} | {fmt(ratio1)} | {fmt(ratio2)} |")
    md.append("")

    # ---------------- fixed cost of a frame
    clears = [n for n in sorted(set(peer1) | set(peer2)) if n.endswith("/clear_only")]
    if clears:
        md.append("## Clear-only frames (llvmpipe: glClear + glFinish, i.e. clear + copy-out to the user's buffer)\n")
        md.append("| benchmark | ms/frame (1 thr) | ms/frame (2 thr) |")
        md.append("|---|---|---|")
        for n in clears:
            md.append(f"| {n} | {fmt(peer1.get(n, (None,))[0])} | {fmt(peer2.get(n, (None,))[0])} |")
        md.append("")

    # ---------------- malloc effect
    if peer_default:
        md.append("## glibc's default malloc vs the tuned peer (llvmpipe, 2 threads)\n")
        md.append("| benchmark | default malloc ms/frame | tuned ms/frame | slowdown |")
        md.append("|---|---|---|---|")
        for name in sorted(peer_default):
            if name in peer2:
                md.append(f"| {name} | {fmt(peer_default[name][0])} | {fmt(peer2[name][0])} | "
                          f"{fmt(peer_default[name][0] / peer2[name][0])}x |")
        md.append("")

    # ---------------- accuracy grid (all configurations)
    if acc:
        md.append("## Accuracy of every configuration (main grid)\n")
        md.append("| renderer | configuration | interpolator | precision | math | mesh | lights | max err | RMSE | "
                  "PSNR dB | differing px | max err HDR | RMSE HDR | silhouette px (ref only / test only) |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in acc["records"]:
            if r["variant"] != "base":
                continue
            md.append(f"| {r['system']} | {r['config']} | {r['interpolator']} | {r['precision']} | {r['math']} | "
                      f"{r['tessellation']} | {r['lights']} | {fmt(r['max_abs_8bit'])} | {fmt(r['rmse_8bit'])} | "
                      f"{fmt_psnr(r['psnr_8bit'])} | {fmt(r['differing'])} | {fmt(r['max_abs_hdr'])} | "
                      f"{fmt(r['rmse_hdr'])} | {r['reference_only']} / {r['test_only']} |")
        md.append("")
        md.append("## Extremes (uv20k, one directional light unless noted)\n")
        md.append("- `grazing`: only pixels where the reference's |N.L| < 1e-3 (the terminator).")
        md.append("- `shininess=n`: n = 1, 128, 1e4 (fixed-function GL accepts n <= 128 only, so llvmpipe's "
                  "fixed-function modes are absent at 1e4).")
        md.append("- `scale=k`: every length times k (attenuation rescaled so the image is the same).")
        md.append("- `offset=1e6`: the scene and the eye moved 1e6 units along x; vertices are given in world "
                  "coordinates (float) and the modelview removes the offset, as an application with world-space "
                  "vertex data would do.\n")
        md.append("| variant | region | mesh | renderer | configuration | max err | RMSE | PSNR dB | differing px | "
                  "RMSE HDR | silhouette px (ref only / test only) |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in acc["records"]:
            if r["variant"] == "base":
                continue
            region = r["region"].replace("|", "\\|")
            md.append(f"| {r['variant']} | {region} | {r['tessellation']} | {r['system']} | {r['config']} | "
                      f"{fmt(r['max_abs_8bit'])} | "
                      f"{fmt(r['rmse_8bit'])} | {fmt_psnr(r['psnr_8bit'])} | {fmt(r['differing'])} | "
                      f"{fmt(r['rmse_hdr'])} | {r['reference_only']} / {r['test_only']} |")
        md.append("")

    # ---------------- figure
    panels = []
    for tess in ("uv20k", "uv200k"):
        pts = []
        for res, t, lights, system, config, name in rows:
            if res != "1920x1080" or t != tess or lights != "dir1":
                continue
            r = acc_of(config, tess, lights)
            if not r:
                continue
            if system == "peer":
                if name not in peer1:
                    continue
                pts.append((peer1[name][0], r["rmse_8bit"], config, "peer"))
            elif config_threads(config) == 1:  # the figure compares one-thread frames
                pts.append((illum[name][0], r["rmse_8bit"], config, "illum"))
        panels.append((f"1920x1080, {tess}, one directional light", pts))
    write_svg(a.out_svg, panels)
    md.append("## Pareto fronts\n")
    for title, pts in panels:
        front = pareto(pts)
        if front:
            md.append(f"- {title}: " + ", ".join(
                f"{p[2]} ({'llvmpipe' if p[3] == 'peer' else 'illum'}, {fmt(p[0])} ms, RMSE {fmt(p[1])})" for p in front))
    md.append("")
    md.append("## Figure\n")
    md.append(f"![error vs time per frame]({os.path.basename(a.out_svg)})\n")
    md.append("8-bit RMSE against the exact reference vs ms/frame at 1920x1080, one thread for both (llvmpipe with "
              "LP_NUM_THREADS=1; illum's `_t2` configurations are in the tables only), log-log; "
              "the dashed line is the Pareto front (no configuration is both faster and more accurate than a "
              "point on it). RMSE 0 is drawn at 0.01.\n")

    with open(a.out_md, "w") as f:
        f.write("\n".join(md) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
