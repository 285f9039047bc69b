#!/usr/bin/env python3
"""The learned-symbols pipeline's pieces beside their Python peers, on the
points `taskstudio bench symbols --peers DIR` wrote (the corridor
simulator's terminal scans and actions):

    python scripts/bench_symbols_peers.py --bin target/release/taskstudio --dir target/bench/symbols-peers [--json OUT.json]

- DBSCAN: `taskstudio cluster dbscan` against scikit-learn's DBSCAN with the
  same eps and min_samples, per skill: labels that agree (%), and seconds.
- One-class SVM: `taskstudio classify one-class-svm` against scikit-learn's
  OneClassSVM (sigmoid kernel, nu 0.1, gamma "scale", coef0 0, as the
  authors' code ran it) trained on each cluster and tested on every scan of
  the skill: inlier decisions that agree (%), the largest difference of the
  decision values, and seconds.
- Change points: ruptures' PELT (least-squares cost, minimum segment 0.5 s)
  on the same moving rows of (v, ω), each dimension divided by its noise
  (from its first differences), with BIC's penalty d · log(n), scored (where each skill
  but the last ends) against the simulator's truth with the same one-to-one matching within 0.5 s as ours.

Our seconds include starting the binary and reading the CSV; scikit-learn's
include reading the CSV with numpy.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import ruptures
from sklearn.cluster import DBSCAN
from sklearn.svm import OneClassSVM


def ours(cmd):
    start = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out), time.perf_counter() - start


def matches(truth, predicted, tolerance):
    pairs = sorted((abs(a - b), i, j) for i, a in enumerate(truth) for j, b in enumerate(predicted) if abs(a - b) <= tolerance)
    used_t, used_p, m = set(), set(), 0
    for _, i, j in pairs:
        if i not in used_t and j not in used_p:
            used_t.add(i)
            used_p.add(j)
            m += 1
    return m


def f1(m, t, p):
    precision = m / p if p else (1.0 if t == 0 else 0.0)
    recall = m / t if t else 1.0
    return 0.0 if precision + recall == 0 else 2 * precision * recall / (precision + recall)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--json")
    args = ap.parse_args()
    meta = json.load(open(os.path.join(args.dir, "meta.json")))
    eps, min_samples = meta["eps"], meta["min_samples"]
    report = {"dbscan": [], "svm": [], "changepoints": {}}

    print(f"\n## Learned-symbol pieces beside scikit-learn and ruptures (eps {eps}, min_samples {min_samples})\n")
    print("| skill | scans | DBSCAN labels agree | ours s | scikit-learn s | clusters |")
    print("|---|---|---|---|---|---|")
    svm_rows = []
    for skill in meta["skills"]:
        path = os.path.join(args.dir, f"skill-{skill}.csv")
        theirs_start = time.perf_counter()
        points = np.loadtxt(path, delimiter=",", ndmin=2)
        labels = DBSCAN(eps=eps, min_samples=min_samples).fit_predict(points)
        theirs_s = time.perf_counter() - theirs_start
        mine, ours_s = ours([args.bin, "cluster", "dbscan", "--eps", str(eps), "--min-samples", str(min_samples), "--input", path, "--json"])
        agree = float(np.mean(np.array(mine["labels"]) == labels)) * 100
        clusters = int(labels.max()) + 1
        print(f"| {skill} | {len(points)} | {agree:.1f} % | {ours_s:.3f} | {theirs_s:.3f} | {clusters} |")
        report["dbscan"].append({"skill": skill, "scans": len(points), "agree": agree, "ours_s": ours_s, "sklearn_s": theirs_s, "clusters": clusters})
        for c in range(clusters):
            members = points[labels == c]
            with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
                np.savetxt(f, members, delimiter=",", fmt="%.17g")
                train = f.name
            try:
                start = time.perf_counter()
                model = OneClassSVM(kernel="sigmoid", nu=0.1, gamma="scale", coef0=0.0).fit(members)
                decision = model.decision_function(points)
                theirs_s = time.perf_counter() - start
                mine, ours_s = ours([args.bin, "classify", "one-class-svm", "--kernel", "sigmoid", "--nu", "0.1", "--gamma", "scale", "--train", train, "--test", path, "--json"])
            finally:
                os.unlink(train)
            agree = float(np.mean(np.array(mine["inlier"]) == (decision > 0))) * 100
            diff = float(np.max(np.abs(np.array(mine["decision"]) - decision)))
            svm_rows.append((skill, c, len(members), agree, diff, ours_s, theirs_s))
            report["svm"].append({"skill": skill, "cluster": c, "train": len(members), "agree": agree, "max_decision_diff": diff, "ours_s": ours_s, "sklearn_s": theirs_s})

    print("\n| skill | cluster | training scans | inlier decisions agree | largest decision difference | ours s | scikit-learn s |")
    print("|---|---|---|---|---|---|---|")
    for skill, c, n, agree, diff, ours_s, theirs_s in svm_rows:
        print(f"| {skill} | {c} | {n} | {agree:.1f} % | {diff:.2e} | {ours_s:.3f} | {theirs_s:.3f} |")

    demos = json.load(open(os.path.join(args.dir, "changepoints.json")))
    tolerance = demos["tolerance_rows"]
    m = t = p = 0
    start = time.perf_counter()
    for d in demos["demonstrations"]:
        actions = np.array(d["actions"], dtype=float)
        moving = np.flatnonzero(np.any(actions != 0.0, axis=1))
        signal = actions[moving]
        if len(signal) < 2 * tolerance:
            predicted = []
        else:
            # Each dimension scaled by its own noise (the median absolute first
            # difference, or their spread where most differences are 0), so the
            # penalty of a unit-variance signal applies: BIC's d log(n).
            diffs = np.diff(signal, axis=0)
            mad = np.median(np.abs(diffs - np.median(diffs, axis=0)), axis=0) * 1.4826 / math.sqrt(2)
            spread = np.std(diffs, axis=0) / math.sqrt(2)
            sigma = np.where(mad > 0, mad, spread) + 1e-9
            signal = signal / sigma
            pen = math.log(len(signal)) * signal.shape[1]
            bkps = ruptures.Pelt(model="l2", min_size=tolerance).fit(signal).predict(pen=pen)
            # A breakpoint b ends a segment before moving row b: where that skill ends.
            predicted = [int(moving[b - 1]) + 1 for b in bkps[:-1]]
        m += matches(d["truth"], predicted, tolerance)
        t += len(d["truth"])
        p += len(predicted)
    elapsed = time.perf_counter() - start
    ruptures_f1 = f1(m, t, p)
    print(f"\n| change points (±{tolerance} rows) | F1 | precision | recall | seconds |")
    print("|---|---|---|---|---|")
    print(f"| ours (sticky HDP-HMM, Viterbi, 0.5 s filter) | {demos['ours']['f1']:.3f} | {demos['ours']['precision']:.3f} | {demos['ours']['recall']:.3f} | {demos['ours']['seconds']:.1f} |")
    precision = m / p if p else (1.0 if t == 0 else 0.0)
    recall = m / t if t else 1.0
    print(f"| ruptures PELT (l2 on noise-scaled (v, ω), pen d log(n)) | {ruptures_f1:.3f} | {precision:.3f} | {recall:.3f} | {elapsed:.1f} |")
    report["changepoints"] = {"ours": demos["ours"], "ruptures": {"f1": ruptures_f1, "precision": precision, "recall": recall, "seconds": elapsed}}
    if args.json:
        json.dump(report, open(args.json, "w"), indent=2)


if __name__ == "__main__":
    sys.exit(main())
