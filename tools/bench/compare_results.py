"""Differences of flexdyn simulate results from a reference run (tools/bench/integrator_accuracy.sh).

Usage: compare_results.py REFERENCE.h5 RESULTS.h5 ...
For each dataset: max |x - x_ref| / peak, RMS (x - x_ref) / peak and (peak - peak_ref) / peak_ref,
peak = max |x_ref| over the run and the dataset's columns.
"""
import sys

import h5py
import numpy as np

DATASETS = [
    ("loads/array_1/modal_acceleration/force", "array F (acc)"),
    ("loads/array_1/modal_acceleration/moment", "array M (acc)"),
    ("loads/array_1/modal_displacement/moment", "array M (disp)"),
    ("loads/module_1/modal_acceleration/force", "module F (acc)"),
    ("loads/module_1/modal_displacement/force", "module F (disp)"),
    ("states/array_1/hinge_angles", "hinge angle"),
    ("states/attitude", "attitude"),
    ("states/rate", "body rate"),
    ("states/array_1/modes", "array modes"),
    ("states/core/modes", "core modes"),
]


def main(ref_name, names):
    ref = h5py.File(ref_name, "r")
    print("| dataset | " + " | ".join(names) + " |")
    print("|---" * (len(names) + 1) + "|")
    files = [h5py.File(n, "r") for n in names]
    for path, label in DATASETS:
        a = ref[path][()]
        peak = np.abs(a).max()
        cells = []
        for f in files:
            b = f[path][()]
            d = b - a
            cells.append("%.1e / %.0e / %+.0e" % (np.abs(d).max() / peak,
                                                  np.sqrt((d ** 2).mean()) / peak,
                                                  (np.abs(b).max() - peak) / peak))
        print("| %s (peak %.4g) | %s |" % (label, peak, " | ".join(cells)))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
