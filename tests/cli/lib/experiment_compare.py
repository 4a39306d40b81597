"""Compares a CI-sized `tactile experiment table-5.x` run with its committed expectation
(tests/cli/experiment.sh), with tolerances derived from the seed-to-seed spread.

  compare GOT.json EXPECTED.json SPREAD.json TABLE   exit 1 listing the differences
  selftest EXPECTED.json SPREAD.json TABLE           exit 1 unless every 5 % regression of a
                                                     row's magnitude fails the comparison
  spread TABLE OUT.json RUN1.json RUN2.json ...      the spread over runs of several seeds

Tolerance of a metric's mean or std: K_SPREAD times its standard deviation over the seeds
of SPREAD.json (same settings, other seeds), at least FLOOR_MM (the last digits of a
compiler or library change); the probing counts must agree exactly, the Kinect point counts
within the seed-to-seed spread as well.
"""
import json
import statistics
import sys

K_SPREAD = 0.1  # a tenth of the seed-to-seed standard deviation (see experiment.sh)
FLOOR_MM = 0.0005
REGRESSION = 1.05  # the self test: every magnitude 5 % worse must be caught
TABLE_KEYS = ("rows", "rows_tactile", "rows_tactile_truth", "rows_kinect_truth")
METRICS = ("c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z")
MAGNITUDES = ("c2m", "c2c")  # non-negative distances: a regression makes them larger
COUNTS = ("contacts", "missing", "blocked_by_case")


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def tolerance(spread, table, key, name, metric, stat):
    sigma = spread.get(table, {}).get(key, {}).get(name, {}).get(metric, {}).get(stat, 0.0)
    return max(FLOOR_MM, K_SPREAD * sigma)


def differences(got, want, spread, table):
    bad = []
    for key in TABLE_KEYS:
        if key not in want:
            continue
        g_rows, w_rows = got.get(key, []), want[key]
        if [r["name"] for r in g_rows] != [r["name"] for r in w_rows]:
            bad.append(f"{key}: names differ")
            continue
        for g, w in zip(g_rows, w_rows):
            where = f"{key} {g['name']}"
            if "error" in g:
                bad.append(f"{where}: {g['error']}")
                continue
            for count in COUNTS:
                if count in w.get("probing", {}) and g["probing"][count] != w["probing"][count]:
                    bad.append(f"{where} {count}: {g['probing'][count]} != {w['probing'][count]}")
            if "kinect" in w:
                a, b = g["kinect"]["points"], w["kinect"]["points"]
                allowed = max(1.0, K_SPREAD * spread.get(table, {}).get(key, {})
                              .get(g["name"], {}).get("kinect_points", 0.0))
                if abs(a - b) > allowed:
                    bad.append(f"{where} Kinect points: {a} vs expected {b} (tolerance {allowed:.0f})")
            for metric in METRICS:
                if metric not in w:
                    continue
                if metric not in g:
                    bad.append(f"{where} {metric} missing")
                    continue
                for stat in ("mean", "std"):
                    a, b = g[metric][stat], w[metric][stat]
                    tol = tolerance(spread, table, key, g["name"], metric, stat)
                    if abs(a - b) > tol:
                        bad.append(f"{where} {metric}.{stat}: {a:.5f} vs expected {b:.5f} "
                                   f"(tolerance {tol:.5f})")
    return bad


def selftest(want, spread, table):
    missed = []
    for key in TABLE_KEYS:
        for i, row in enumerate(want.get(key, [])):
            for metric in MAGNITUDES:
                for stat in ("mean", "std"):
                    if metric not in row or row[metric][stat] <= 0:
                        continue
                    worse = json.loads(json.dumps(want))
                    worse[key][i][metric][stat] *= REGRESSION
                    if not differences(worse, want, spread, table):
                        missed.append(f"{key} {row['name']} {metric}.{stat}")
    return missed


def spread_of(runs):
    out = {}
    first = runs[0]
    for key in TABLE_KEYS:
        if key not in first:
            continue
        for i, row in enumerate(first[key]):
            entry = out.setdefault(key, {}).setdefault(row["name"], {})
            rows = [r[key][i] for r in runs]
            for metric in METRICS:
                if metric in row:
                    entry[metric] = {stat: statistics.stdev(r[metric][stat] for r in rows)
                                     for stat in ("mean", "std")}
            if "kinect" in row:
                entry["kinect_points"] = statistics.stdev(r["kinect"]["points"] for r in rows)
    return out


def main(argv):
    mode = argv[1]
    if mode == "compare":
        got, want, spread, table = load(argv[2]), load(argv[3]), load(argv[4]), argv[5]
        bad = differences(got, want, spread, table)
        if bad:
            print(f"{argv[2]} differs from {argv[3]}:\n  " + "\n  ".join(bad))
            return 1
        return 0
    if mode == "selftest":
        want, spread, table = load(argv[2]), load(argv[3]), argv[4]
        missed = selftest(want, spread, table)
        if missed:
            print(f"{table}: a 5 % regression passes the comparison for: " + ", ".join(missed))
            return 1
        return 0
    if mode == "spread":
        table, out = argv[2], argv[3]
        runs = [load(p) for p in argv[4:]]
        spreads = load(out) if len(runs) and __import__("os").path.exists(out) else {}
        spreads[table] = spread_of(runs)
        with open(out, "w", encoding="utf-8") as f:
            json.dump(spreads, f, indent=1, sort_keys=True)
            f.write("\n")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
