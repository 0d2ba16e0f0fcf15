"""build/bench/results.json, the one file `make bench` fills: each benchmark script writes its
own section and keeps the others."""
import json
import os


def merge_results(path, section, data):
    """Writes data under `section` of the JSON file at path, keeping its other sections."""
    results = {}
    if os.path.exists(path):
        with open(path) as f:
            results = json.load(f)
    results[section] = data
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        json.dump(results, f, indent=2)
    print("wrote", path, "(" + section + ")")
