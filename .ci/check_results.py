#!/usr/bin/env python3
"""Compares the `receivers` of each example's summary.json (soil_ensemble_summary.json for a
soil ensemble) with examples/reference_results.

Usage: check_results.py RUN_DIR  (RUN_DIR/<example>/summary.json, as .ci/run writes them)

Every number (PPV, TRRL, v_eff, KB, energy, per receiver and component) must agree to a
relative 1e-12: far below any physical change, above nothing but a platform's last-bit
difference. A change of results is deliberate: regenerate the reference files with
`.ci/check_results.py RUN_DIR --update` and say so in the CHANGELOG.
"""
import json
import math
import os
import sys

REFERENCE = os.path.join(os.path.dirname(__file__), "..", "examples", "reference_results")
TOLERANCE = 1e-12


def leaves(value, path=""):
    if isinstance(value, dict):
        for k in sorted(value):
            yield from leaves(value[k], f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, value


def main():
    run_dir = sys.argv[1]
    update = "--update" in sys.argv[2:]
    failures, compared, exact = [], 0, 0
    for file in sorted(os.listdir(REFERENCE)):
        if not file.endswith(".json"):
            continue
        name = file[:-5]
        summary = os.path.join(run_dir, name, "summary.json")
        if not os.path.exists(summary):  # a soil ensemble's run
            summary = os.path.join(run_dir, name, "soil_ensemble_summary.json")
        got = json.load(open(summary))["receivers"]
        ref_path = os.path.join(REFERENCE, file)
        if update:
            with open(ref_path, "w") as out:
                json.dump({"example": name + ".toml", "receivers": got}, out, indent=1, sort_keys=True)
                out.write("\n")
            continue
        want = json.load(open(ref_path))["receivers"]
        a, b = dict(leaves(got)), dict(leaves(want))
        if a.keys() != b.keys():
            failures.append(f"{name}: keys differ: {sorted(a.keys() ^ b.keys())[:5]}")
            continue
        for key, ref in b.items():
            val = a[key]
            compared += 1
            if val == ref:
                exact += 1
            elif val is None or ref is None or not math.isclose(val, ref, rel_tol=TOLERANCE, abs_tol=0.0):
                failures.append(f"{name}: {key} = {val}, reference {ref}")
    if update:
        print("reference results rewritten")
        return 0
    for f in failures:
        print("DIFFERENT", f)
    print(f"{compared} values compared, {exact} identical, {len(failures)} outside {TOLERANCE:g}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
