#!/usr/bin/python3
"""ridelab golden data: writes random .fis files that cover every membership shape, operator,
hedge and defuzzifier that GNU Octave's fuzzy-logic-toolkit evaluates, and input rows for each.

    random_fis.py OUT_DIR [--count N] [--seed S]

Parameters respect the toolkit's own checks (trimf a < b < c, integer gbellmf b, ...), and
dsigmf is generated with sig1 >= sig2 everywhere so that Octave's clamp and MATLAB's abs agree.
linsmf/linzmf and probor are not in the toolkit; they are tested against analytic values.
"""
import argparse
import pathlib
import numpy as np

SHAPES = ["trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf",
          "pimf", "smf", "zmf"]
AND = ["min", "prod", "algebraic_product", "bounded_difference", "einstein_product",
       "hamacher_product", "drastic_product"]
OR = ["max", "sum", "algebraic_sum", "bounded_sum", "einstein_sum", "hamacher_sum", "drastic_sum"]
IMP = ["min", "prod", "algebraic_product", "bounded_difference", "einstein_product",
       "hamacher_product", "drastic_product"]
AGG = ["max", "sum", "algebraic_sum", "bounded_sum", "einstein_sum", "hamacher_sum",
       "drastic_sum"]
MAMDANI_DEFUZZ = ["centroid", "bisector", "mom", "som", "lom"]
HEDGES = ["", ".05", ".20", ".30", ".40", ".25", ".15"]


def fmt(v):
    return repr(float(v))


def sorted_points(rng, lo, hi, n):
    while True:
        p = np.sort(rng.uniform(lo, hi, n))
        if np.all(np.diff(p) > 1e-3 * (hi - lo)):
            return p


def term(rng, shape, lo, hi):
    w = hi - lo
    a, b = lo - 0.2 * w, hi + 0.2 * w
    if shape == "trimf":
        return sorted_points(rng, a, b, 3)
    if shape in ("trapmf", "pimf"):
        return sorted_points(rng, a, b, 4)
    if shape == "gaussmf":
        return [rng.uniform(0.05, 0.4) * w, rng.uniform(lo, hi)]
    if shape == "gauss2mf":
        c1, c2 = sorted_points(rng, lo, hi, 2)
        return [rng.uniform(0.05, 0.3) * w, c1, rng.uniform(0.05, 0.3) * w, c2]
    if shape == "gbellmf":
        return [rng.uniform(0.05, 0.4) * w, int(rng.integers(1, 5)), rng.uniform(lo, hi)]
    if shape == "sigmf":
        return [rng.choice([-1, 1]) * rng.uniform(2, 20) / w, rng.uniform(lo, hi)]
    if shape == "dsigmf":  # sig(a1, c1) - sig(a2, c2) >= 0 everywhere: a1 = a2 > 0, c1 < c2
        c1, c2 = sorted_points(rng, lo, hi, 2)
        k = rng.uniform(2, 20) / w
        return [k, c1, k, c2]
    if shape == "psigmf":
        c1, c2 = sorted_points(rng, lo, hi, 2)
        return [rng.uniform(2, 20) / w, c1, -rng.uniform(2, 20) / w, c2]
    if shape in ("smf", "zmf"):
        return sorted_points(rng, a, b, 2)
    raise ValueError(shape)


def variable(rng, kind, index, n_terms, sugeno_output=False, n_in=0, shapes=None):
    lo = float(np.round(rng.uniform(-10, 10), 3))
    hi = float(np.round(lo + rng.uniform(0.5, 20), 3))
    lines = [f"[{kind}{index}]", f"Name='{kind.lower()}{index}'", f"Range=[{fmt(lo)} {fmt(hi)}]",
             f"NumMFs={n_terms}"]
    for k in range(n_terms):
        if sugeno_output:
            if rng.random() < 0.5:
                lines.append(f"MF{k+1}='c{k+1}':'constant',[{fmt(rng.uniform(lo, hi))}]")
            else:
                coef = rng.uniform(-1, 1, n_in + 1)
                lines.append(f"MF{k+1}='l{k+1}':'linear',[{' '.join(fmt(c) for c in coef)}]")
        else:
            shape = shapes[k] if shapes else SHAPES[int(rng.integers(len(SHAPES)))]
            p = term(rng, shape, lo, hi)
            lines.append(f"MF{k+1}='{shape}{k+1}':'{shape}',[{' '.join(fmt(x) for x in p)}]")
    return lines, (lo, hi)


def clause(rng, n_terms, allow_zero):
    if allow_zero and rng.random() < 0.25:
        return "0"
    t = int(rng.integers(1, n_terms + 1))
    sign = "-" if rng.random() < 0.2 else ""
    hedge = HEDGES[int(rng.integers(len(HEDGES)))] if rng.random() < 0.35 else ""
    return f"{sign}{t}{hedge}"


def make_fis(rng, index, sugeno, ops):
    n_in = int(rng.integers(1, 4))
    n_out = int(rng.integers(1, 3))
    and_m, or_m, imp, agg, defuzz = ops
    lines = ["[System]", f"Name='random{index}'", f"Type='{'sugeno' if sugeno else 'mamdani'}'",
             "Version=2.0", f"NumInputs={n_in}", f"NumOutputs={n_out}"]
    body, ranges, terms_in, terms_out = [], [], [], []
    for i in range(n_in):
        n = int(rng.integers(2, 6))
        v, r = variable(rng, "Input", i + 1, n)
        body += v + [""]
        ranges.append(r)
        terms_in.append(n)
    for j in range(n_out):
        n = int(rng.integers(2, 6))
        v, _ = variable(rng, "Output", j + 1, n, sugeno_output=sugeno, n_in=n_in)
        body += v + [""]
        terms_out.append(n)
    n_rules = int(rng.integers(3, 13))
    rules = []
    for _ in range(n_rules):
        ante = [clause(rng, terms_in[i], True) for i in range(n_in)]
        if all(a == "0" for a in ante):
            ante[0] = str(int(rng.integers(1, terms_in[0] + 1)))
        cons = [clause(rng, terms_out[j], j > 0) for j in range(n_out)]
        weight = [1, 1, 0.5, float(np.round(rng.uniform(0.1, 1), 3))][int(rng.integers(4))]
        rules.append(f"{' '.join(ante)}, {' '.join(cons)} ({fmt(weight)}) : {int(rng.integers(1, 3))}")
    lines += [f"NumRules={n_rules}", f"AndMethod='{and_m}'", f"OrMethod='{or_m}'",
              f"ImpMethod='{imp}'", f"AggMethod='{agg}'", f"DefuzzMethod='{defuzz}'", ""]
    return "\n".join(lines + body + ["[Rules]"] + rules) + "\n", ranges


def inputs_for(rng, ranges, n_random=40):
    rows = [[r[0] for r in ranges], [r[1] for r in ranges]]
    for _ in range(n_random):
        rows.append([rng.uniform(lo, hi) for lo, hi in ranges])
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--count", type=int, default=48)
    ap.add_argument("--seed", type=int, default=20261213)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    out = pathlib.Path(a.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for k in range(a.count):
        sugeno = k % 4 == 3
        # cycle through every operator and defuzzifier so that each is covered several times
        ops = (AND[k % len(AND)], OR[(k // 2) % len(OR)], IMP[(k // 3) % len(IMP)],
               "sum" if sugeno else AGG[k % len(AGG)],
               ["wtaver", "wtsum"][k // 4 % 2] if sugeno else MAMDANI_DEFUZZ[k % 5])
        text, ranges = make_fis(rng, k + 1, sugeno, ops)
        name = f"random_{k+1:02d}"
        (out / f"{name}.fis").write_text(text)
        rows = inputs_for(rng, ranges)
        (out / f"{name}.inputs.csv").write_text(
            "\n".join(",".join(fmt(x) for x in r) for r in rows) + "\n")


if __name__ == "__main__":
    main()
