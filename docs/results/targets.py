#!/usr/bin/env python3
"""Judge issue 11's movement targets from per-seed experiment results (results.csv).

Usage: docs/results/targets.py [DIR]   (DIR defaults to this script's folder)
Reads DIR/results.csv (the default run), DIR/ablations/fsm-no-mistakes/results.csv,
DIR/ablations/curve-T/results.csv (T = 600, 1800, 6000, 20000), DIR/ablations/symmetry-0-T,
DIR/ablations/random-mistakes/results.csv, DIR/ablations/chance-memory-0/results.csv and
DIR/ablations/reward-{fixed,learned,learned-beta0}/results.csv and
DIR/ablations/reward-walker-{ref,fixed,learned}/results.csv (issue 16), and prints Markdown tables, each
after a '<!-- table: NAME -->' line (fill_doc.py puts them in docs/EXPERIMENTS.md).

Every comparison is paired by seed (same arena, same demonstrator stream: see the protocol) and
judged on the 95% t interval of the per-seed differences, all seeds kept.
"""
import csv
import math
import os
import sys

HERE = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
STATE = "ego"
SHIPPED = "mdp"  # the shipped default: ego state, mdp mode
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 14: 2.145, 19: 2.093, 29: 2.045}


def tq(df):
    if df in T975:
        return T975[df]
    keys = sorted(T975)
    for k in keys:
        if k >= df:
            return T975[k]
    return 1.96


def load(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def per_seed(rows, cond, demo, col):
    out = {}
    for r in rows:
        if r["state"] == STATE and r["condition"] == cond and r["demonstrator"] == demo:
            v = r.get(col, "")
            out[int(r["seed"])] = float(v) if v not in ("", None) else math.nan
    return out


def demos_of(rows):
    """The demonstrators of the STATE rows, in first-seen order."""
    out = []
    for r in rows:
        if r["state"] == STATE and r["demonstrator"] not in out:
            out.append(r["demonstrator"])
    return out


def ci(values):
    v = [x for x in values if not math.isnan(x)]
    n = len(v)
    if n == 0:
        return math.nan, math.nan, 0
    m = sum(v) / n
    if n < 2:
        return m, math.nan, n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, tq(n - 1) * sd / math.sqrt(n), n


def paired(a, b):
    """mean and CI half-width of a - b over the seeds both have."""
    seeds = sorted(set(a) & set(b))
    return ci([a[s] - b[s] for s in seeds])


def fmt(m, h=None, d=3):
    if math.isnan(m):
        return "–"
    if h is None or math.isnan(h):
        return f"{m:.{d}f}"
    return f"{m:.{d}f} ± {h:.{d}f}"


def mark(ok):
    return "yes" if ok else "**no**"


def main():
    rows = load(os.path.join(HERE, "results.csv"))
    fsm0 = load(os.path.join(HERE, "ablations", "fsm-no-mistakes", "results.csv"))
    demos = []
    for r in rows:
        if r["state"] == STATE and r["demonstrator"] not in demos:
            demos.append(r["demonstrator"])
    col = lambda cond, d, c, src=rows: per_seed(src, cond, d, c)

    print("<!-- table: targets-dodging -->")
    print("| demonstrator | hits per ball (mdp) | FSM, no mistakes | mdp − FSM₀ (paired) | "
          "<= 0.02 | not worse than FSM₀ |")
    print("|---|---|---|---|---|---|")
    for d in demos:
        mdp = col(SHIPPED, d, "npc_hit_rate")
        ref = col("fsm", d, "npc_hit_rate", fsm0)
        m, h, _ = ci(mdp.values())
        fm, fh, _ = ci(ref.values())
        dm, dh, _ = paired(mdp, ref)
        exempt = d in ("charger", "random")
        ok1 = "exempt" if exempt else mark(m <= 0.02)
        ok2 = mark(dm - dh <= 0) if not math.isnan(dm) else "–"
        print(f"| {d} | {fmt(m, h, 4)} | {fmt(fm, fh, 4)} | {fmt(dm, dh, 4)} | {ok1} | {ok2} |")
    print()

    print("<!-- table: targets-movement -->")
    print("| demonstrator | metric | mdp | demonstrator | FSM | random walker | "
          "within 0.1 of the demonstrator, or as good as the FSM | not worse than random |")
    print("|---|---|---|---|---|---|---|---|")
    for d in demos:
        for metric, npc_col, demo_col, better in (
                ("stuck index", "stuck_index", "demo_stuck_index", -1),
                ("jitter", "npc_jitter", "demo_jitter", -1),
                ("cell coverage", "cell_coverage", "demo_cell_coverage", +1)):
            mdp = col(SHIPPED, d, npc_col)
            own = col(SHIPPED, d, demo_col)
            fsm = col("fsm", d, npc_col)
            rnd = col("random", d, npc_col)
            m, h, _ = ci(mdp.values())
            om, oh, _ = ci(own.values())
            fm, fh, _ = ci(fsm.values())
            rm, rh, _ = ci(rnd.values())
            dd, ddh, _ = paired(mdp, own)
            df, dfh, _ = paired(mdp, fsm)
            dr, drh, _ = paired(mdp, rnd)
            near_demo = not math.isnan(dd) and abs(dd) <= 0.1
            # "as good as the FSM": not significantly worse (the CI of the paired difference
            # reaches the FSM's side of 0).
            as_fsm = not math.isnan(df) and (df - dfh <= 0 if better < 0 else df + dfh >= 0)
            not_rnd = not math.isnan(dr) and (dr - drh <= 0 if better < 0 else dr + drh >= 0)
            print(f"| {d} | {metric} | {fmt(m, h)} | {fmt(om, oh)} | {fmt(fm, fh)} | "
                  f"{fmt(rm, rh)} | {mark(near_demo or as_fsm)} | {mark(not_rnd)} |")
    print()

    print("<!-- table: targets-engagement -->")
    print("| demonstrator | stalemates (all seeds) | balls faced / 1000 (mdp, FSM, demo) | "
          "thrown / 1000 (mdp, FSM, demo) | no stalemate | engaged |")
    print("|---|---|---|---|---|---|")
    for d in demos:
        st = sum(v for v in col(SHIPPED, d, "stalemates").values() if not math.isnan(v))
        faced = [ci(col(c, d, k).values())[0] for c, k in
                 ((SHIPPED, "npc_balls_at_per_1000"), ("fsm", "npc_balls_at_per_1000"),
                  (SHIPPED, "demo_balls_at_per_1000"))]
        thrown = [ci(col(c, d, k).values())[0] for c, k in
                  ((SHIPPED, "npc_throws_per_1000"), ("fsm", "npc_throws_per_1000"),
                   (SHIPPED, "demo_throws_per_1000"))]
        ok = lambda v: v[0] >= 0.8 * v[1] or abs(v[0] - v[2]) <= 0.2 * v[2]
        print(f"| {d} | {st:.0f} | {faced[0]:.1f}, {faced[1]:.1f}, {faced[2]:.1f} | "
              f"{thrown[0]:.1f}, {thrown[1]:.1f}, {thrown[2]:.1f} | {mark(st == 0)} | "
              f"{mark(ok(faced) and ok(thrown))} |")
    print()

    print("<!-- table: targets-imitation -->")
    print("| demonstrator | imitation distance, standing included (mdp) | FSM | random walker | "
          "mdp − FSM | mdp − random | upper bound below both |")
    print("|---|---|---|---|---|---|---|")
    for d in demos:
        mdp = col(SHIPPED, d, "imitation_jsd")
        fsm = col("fsm", d, "imitation_jsd")
        rnd = col("random", d, "imitation_jsd")
        m, h, _ = ci(mdp.values())
        fm, fh, _ = ci(fsm.values())
        rm, rh, _ = ci(rnd.values())
        df, dfh, _ = paired(mdp, fsm)
        dr, drh, _ = paired(mdp, rnd)
        ok = "exempt" if d == "random" else mark(df + dfh < 0 and dr + drh < 0)
        print(f"| {d} | {fmt(m, h)} | {fmt(fm, fh)} | {fmt(rm, rh)} | {fmt(df, dfh)} | "
              f"{fmt(dr, drh)} | {ok} |")
    print()

    print("<!-- table: targets-style -->")
    print("| demonstrator | frame | demonstrator's share | mdp's share | FSM's share | "
          "mdp − demonstrator | within 0.1 |")
    print("|---|---|---|---|---|---|---|")
    for d in demos:
        best = None
        for frame in ("compass", "ball"):
            dm, _, _ = ci(col(SHIPPED, d, f"demo_side_{frame}").values())
            if not math.isnan(dm) and (best is None or abs(dm - 0.5) > best[1]):
                best = (frame, abs(dm - 0.5))
        if best is None:
            continue
        frame = best[0]
        npc = col(SHIPPED, d, f"npc_side_{frame}")
        own = col(SHIPPED, d, f"demo_side_{frame}")
        fsm = col("fsm", d, f"npc_side_{frame}")
        om, oh, _ = ci(own.values())
        m, h, _ = ci(npc.values())
        fm, fh, _ = ci(fsm.values())
        dd, ddh, _ = paired(npc, own)
        print(f"| {d} | {frame} | {fmt(om, oh)} | {fmt(m, h)} | {fmt(fm, fh)} | {fmt(dd, ddh)} | "
              f"{mark(abs(dd) <= 0.1)} |")
    print()

    print("<!-- table: headline -->")
    print("| demonstrator | hits per ball: mdp / FSM | stuck index: mdp / demo / FSM | "
          "jitter: mdp / demo / FSM | imitation distance: mdp / FSM | balls faced per 1000: "
          "mdp / FSM |")
    print("|---|---|---|---|---|---|")
    for d in demos:
        g = lambda cond, c: ci(col(cond, d, c).values())[0]
        print(f"| {d} | {g(SHIPPED, 'npc_hit_rate'):.4f} / {g('fsm', 'npc_hit_rate'):.4f} | "
              f"{g(SHIPPED, 'stuck_index'):.2f} / {g(SHIPPED, 'demo_stuck_index'):.2f} / "
              f"{g('fsm', 'stuck_index'):.2f} | {g(SHIPPED, 'npc_jitter'):.2f} / "
              f"{g(SHIPPED, 'demo_jitter'):.2f} / {g('fsm', 'npc_jitter'):.2f} | "
              f"{g(SHIPPED, 'imitation_jsd'):.3f} / {g('fsm', 'imitation_jsd'):.3f} | "
              f"{g(SHIPPED, 'npc_balls_at_per_1000'):.1f} / "
              f"{g('fsm', 'npc_balls_at_per_1000'):.1f} |")
    print()

    print("<!-- table: movement-ablations -->")
    print("| variant | demonstrator | hits per ball | stuck index | jitter | cell coverage | "
          "imitation distance | balls faced / 1000 | side share (compass, ball) |")
    print("|---|---|---|---|---|---|---|---|---|")
    variants = [("default", rows)] + [
        (v, load(os.path.join(HERE, "ablations", v, "summary.csv")))
        for v in ("moves-greedy", "options-greedy", "moves-soft", "value-loss-0.005",
                  "value-loss-0.1", "beta-0", "beta-2", "line-0", "no-return-fire",
                  "engage-0", "mistakes-0.03", "mistakes-0", "no-calm-style", "no-persistence")]
    for name, src in variants:
        if not src:
            continue
        for d in ("sidestepper", "kiter", "lefty", "brawler", "sniper", "wallrunner"):
            if name == "default":
                g = lambda c: ci(col(SHIPPED, d, c).values())[0]
            else:
                hit = [r for r in src if r["state"] == STATE and r["condition"] == SHIPPED
                       and r["demonstrator"] == d]
                if not hit:
                    continue
                g = lambda c, r=hit[0]: float(r[c + "_mean"]) if r.get(c + "_mean") else math.nan
            print(f"| {name} | {d} | {g('npc_hit_rate'):.4f} | {g('stuck_index'):.3f} | "
                  f"{g('npc_jitter'):.3f} | {g('cell_coverage'):.3f} | {g('imitation_jsd'):.3f} | "
                  f"{g('npc_balls_at_per_1000'):.1f} | {g('npc_side_compass'):.2f}, "
                  f"{g('npc_side_ball'):.2f} |")
    print()

    print("<!-- table: engagement-ablations -->")
    print("| variant | demonstrator | hits per ball | thrown / 1000 | balls faced / 1000 | "
          "stalemates (all seeds) |")
    print("|---|---|---|---|---|---|")
    for name in ("default", "line-0", "no-return-fire", "engage-0", "mistakes-0.03",
                 "mistakes-0"):
        src = load(os.path.join(HERE, "summary.csv") if name == "default" else
                   os.path.join(HERE, "ablations", name, "summary.csv"))
        if not src:
            continue
        for d in ("sidestepper", "kiter", "sniper", "brawler", "wallrunner", "keyboard"):
            hit = [r for r in src if r["state"] == STATE and r["condition"] == SHIPPED
                   and r["demonstrator"] == d]
            if not hit:
                continue
            r = hit[0]
            g = lambda c: float(r[c + "_mean"]) if r.get(c + "_mean") else math.nan
            seeds = float(r["n"]) if r.get("n") else math.nan
            print(f"| {name} | {d} | {g('npc_hit_rate'):.4f} | {g('npc_throws_per_1000'):.1f} | "
                  f"{g('npc_balls_at_per_1000'):.1f} | {g('stalemates') * seeds:.0f} |")
    print()

    print("<!-- table: late-reaction -->")
    print("| demonstrator | hits per ball: late / random | late − random (paired) | "
          "jitter: late / random | late − random (paired) | stuck index: late / random | "
          "late − random (paired) | cell coverage: late / random | stalemates: late / random |")
    print("|---|---|---|---|---|---|---|---|---|")
    rnd = load(os.path.join(HERE, "ablations", "random-mistakes", "results.csv"))
    if rnd:
        for d in demos_of(rnd):
            cells = []
            for c, digits in (("npc_hit_rate", 4), ("npc_jitter", 3), ("stuck_index", 3)):
                a, b = col(SHIPPED, d, c), per_seed(rnd, SHIPPED, d, c)
                am, _, _ = ci(a.values())
                bm, _, _ = ci(b.values())
                dm, dh, _ = paired(a, b)
                cells += [f"{fmt(am, None, digits)} / {fmt(bm, None, digits)}",
                          fmt(dm, dh, digits)]
            cm, _, _ = ci(col(SHIPPED, d, "cell_coverage").values())
            cr, _, _ = ci(per_seed(rnd, SHIPPED, d, "cell_coverage").values())
            sl = sum(col(SHIPPED, d, "stalemates").values())
            sr = sum(per_seed(rnd, SHIPPED, d, "stalemates").values())
            print(f"| {d} | " + " | ".join(cells) +
                  f" | {fmt(cm, None, 3)} / {fmt(cr, None, 3)} | {sl:.0f} / {sr:.0f} |")
    print()

    print("<!-- table: stand-off -->")
    print("| demonstrator | stalemates (all seeds): default / without | "
          "thrown per 1000: default / without | balls faced per 1000: default / without | "
          "hits per ball: default / without | default − without (paired) |")
    print("|---|---|---|---|---|---|")
    off = load(os.path.join(HERE, "ablations", "chance-memory-0", "results.csv"))
    if off:
        for d in demos_of(off):
            sl = sum(col(SHIPPED, d, "stalemates").values())
            so = sum(per_seed(off, SHIPPED, d, "stalemates").values())
            cells = []
            for c in ("npc_throws_per_1000", "npc_balls_at_per_1000"):
                am, _, _ = ci(col(SHIPPED, d, c).values())
                bm, _, _ = ci(per_seed(off, SHIPPED, d, c).values())
                cells.append(f"{fmt(am, None, 1)} / {fmt(bm, None, 1)}")
            a, b = col(SHIPPED, d, "npc_hit_rate"), per_seed(off, SHIPPED, d, "npc_hit_rate")
            am, _, _ = ci(a.values())
            bm, _, _ = ci(b.values())
            dm, dh, _ = paired(a, b)
            print(f"| {d} | {sl:.0f} / {so:.0f} | " + " | ".join(cells) +
                  f" | {fmt(am, None, 4)} / {fmt(bm, None, 4)} | {fmt(dm, dh, 4)} |")
    print()

    print("<!-- table: learning-curve -->")
    print("| training ticks | demonstrator | hits per ball, mdp | FSM | mdp / FSM | "
          "stuck index, mdp | imitation distance, mdp |")
    print("|---|---|---|---|---|---|---|")
    for t in (600, 1800, 6000, 20000):
        cur = load(os.path.join(HERE, "ablations", f"curve-{t}", "results.csv"))
        if not cur:
            continue
        cdemos = demos_of(cur)
        for d in cdemos:
            m, h, _ = ci(per_seed(cur, SHIPPED, d, "npc_hit_rate").values())
            fm, fh, _ = ci(per_seed(cur, "fsm", d, "npc_hit_rate").values())
            sm, sh, _ = ci(per_seed(cur, SHIPPED, d, "stuck_index").values())
            jm, jh, _ = ci(per_seed(cur, SHIPPED, d, "imitation_jsd").values())
            ratio = m / fm if fm > 0 else math.nan
            print(f"| {t} | {d} | {fmt(m, h, 4)} | {fmt(fm, fh, 4)} | {fmt(ratio, None, 2)} | "
                  f"{fmt(sm, sh)} | {fmt(jm, jh)} |")
    print()

    print("<!-- table: symmetry-prior -->")
    print("| training ticks | demonstrator | hits per ball, default | --symmetry-prior 0 | "
          "default − without (paired) | side share to the ball: default, without |")
    print("|---|---|---|---|---|---|")
    for t in (1800, 20000):
        cur = load(os.path.join(HERE, "ablations", f"curve-{t}", "results.csv"))
        off = load(os.path.join(HERE, "ablations", f"symmetry-0-{t}", "results.csv"))
        if not cur or not off:
            continue
        cdemos = demos_of(cur)
        for d in cdemos:
            a = per_seed(cur, SHIPPED, d, "npc_hit_rate")
            b = per_seed(off, SHIPPED, d, "npc_hit_rate")
            m, h, _ = ci(a.values())
            om, oh, _ = ci(b.values())
            dm, dh, _ = ci([a[k] - b[k] for k in a if k in b])
            sa, _, _ = ci(per_seed(cur, SHIPPED, d, "npc_side_ball").values())
            sb, _, _ = ci(per_seed(off, SHIPPED, d, "npc_side_ball").values())
            print(f"| {t} | {d} | {fmt(m, h, 4)} | {fmt(om, oh, 4)} | {fmt(dm, dh, 4)} | "
                  f"{fmt(sa, None, 2)}, {fmt(sb, None, 2)} |")
    print()

    print("<!-- table: learned-reward -->")
    print("| demonstrator | its distance in training | NPC's distance: fixed reward | learned | "
          "learned − demonstrator (paired) | learned within 1.5 | fixed off by > 3 | "
          "hits per ball: fixed / learned | learned − fixed (paired) | upper bound <= 0.005 | "
          "imitation distance: fixed / learned / learned, β = 0 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    fixed = load(os.path.join(HERE, "ablations", "reward-fixed", "results.csv"))
    learned = load(os.path.join(HERE, "ablations", "reward-learned", "results.csv"))
    beta0 = load(os.path.join(HERE, "ablations", "reward-learned-beta0", "results.csv"))
    if fixed and learned:
        for d in demos_of(learned):
            own = per_seed(learned, SHIPPED, d, "demo_train_distance")
            fd = per_seed(fixed, SHIPPED, d, "mean_distance")
            ld = per_seed(learned, SHIPPED, d, "mean_distance")
            om, oh, _ = ci(own.values())
            fm, fh, _ = ci(fd.values())
            lm, lh, _ = ci(ld.values())
            dm, dh, _ = paired(ld, own)
            fdm, _, _ = paired(fd, own)
            fh_ = per_seed(fixed, SHIPPED, d, "npc_hit_rate")
            lh_ = per_seed(learned, SHIPPED, d, "npc_hit_rate")
            hf, _, _ = ci(fh_.values())
            hl, _, _ = ci(lh_.values())
            hd, hdh, _ = paired(lh_, fh_)
            im = [ci(per_seed(src, SHIPPED, d, "imitation_jsd").values())[0]
                  for src in (fixed, learned, beta0)]
            print(f"| {d} | {fmt(om, oh, 2)} | {fmt(fm, fh, 2)} | {fmt(lm, lh, 2)} | "
                  f"{fmt(dm, dh, 2)} | {mark(abs(dm) <= 1.5)} | "
                  f"{'yes' if abs(fdm) > 3 else 'no'} | {hf:.4f} / {hl:.4f} | {fmt(hd, hdh, 4)} | "
                  f"{mark(hd + hdh <= 0.005)} | "
                  f"{' / '.join(fmt(v, None, 3) for v in im)} |")
    print()

    print("<!-- table: learned-reward-tight -->")
    print("| demonstrator | hits per ball: fixed | hand-set weights in cells (prior sd 1e-4) | "
          "learned | hand-set in cells − fixed (paired) | learned − fixed (paired) |")
    print("|---|---|---|---|---|---|")
    tight = load(os.path.join(HERE, "ablations", "reward-learned-tight", "results.csv"))
    if fixed and learned and tight:
        for d in demos_of(tight):
            fh_ = per_seed(fixed, SHIPPED, d, "npc_hit_rate")
            th_ = per_seed(tight, SHIPPED, d, "npc_hit_rate")
            lh_ = per_seed(learned, SHIPPED, d, "npc_hit_rate")
            hf, hfh, _ = ci(fh_.values())
            ht, hth, _ = ci(th_.values())
            hl, hlh, _ = ci(lh_.values())
            td, tdh, _ = paired(th_, fh_)
            ld, ldh, _ = paired(lh_, fh_)
            print(f"| {d} | {fmt(hf, hfh, 4)} | {fmt(ht, hth, 4)} | {fmt(hl, hlh, 4)} | "
                  f"{fmt(td, tdh, 4)} | {fmt(ld, ldh, 4)} |")
    print()

    print("<!-- table: learned-reward-walker -->")
    print("| demonstrator | its distance from a walker that does not chase | "
          "NPC's distance from the walker: fixed reward | learned | learned − demonstrator "
          "(paired) | learned within 1.5 | fixed − demonstrator (paired) | fixed off by > 3 |")
    print("|---|---|---|---|---|---|---|---|")
    ref = load(os.path.join(HERE, "ablations", "reward-walker-ref", "results.csv"))
    wfixed = load(os.path.join(HERE, "ablations", "reward-walker-fixed", "results.csv"))
    wlearned = load(os.path.join(HERE, "ablations", "reward-walker-learned", "results.csv"))
    if ref and wfixed and wlearned:
        for d in demos_of(wlearned):
            own = per_seed(ref, "random", d, "mean_distance")
            fd = per_seed(wfixed, SHIPPED, d, "mean_distance")
            ld = per_seed(wlearned, SHIPPED, d, "mean_distance")
            om, oh, _ = ci(own.values())
            fm, fh, _ = ci(fd.values())
            lm, lh, _ = ci(ld.values())
            dm, dh, _ = paired(ld, own)
            fdm, fdh, _ = paired(fd, own)
            print(f"| {d} | {fmt(om, oh, 2)} | {fmt(fm, fh, 2)} | {fmt(lm, lh, 2)} | "
                  f"{fmt(dm, dh, 2)} | {mark(abs(dm) <= 1.5)} | {fmt(fdm, fdh, 2)} | "
                  f"{'yes' if abs(fdm) > 3 else 'no'} |")
    print()


if __name__ == "__main__":
    main()
