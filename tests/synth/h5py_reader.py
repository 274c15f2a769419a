#!/usr/bin/env python3
"""Reads a flexdyn modal database with h5py, using nothing but docs/schema.md.

Prints one "key: value value ..." line per item (floats as repr, so they round-trip exactly);
tests/synth/ModalDatabaseTest.cpp compares them with what the C++ writer stored.
Usage: h5py_reader.py DB.h5
"""
import sys

import h5py
import numpy as np


def text(v):
    """h5py gives fixed-length strings as bytes, variable-length ones as str."""
    return v.decode("utf-8") if isinstance(v, (bytes, np.bytes_)) else str(v)


def out(key, values):
    print(key + ": " + " ".join(values))


def nums(a):
    return [repr(float(x)) for x in np.ravel(a)]


def ints(a):
    return [str(int(x)) for x in np.ravel(a)]


def csc_to_dense(group):
    """The mass matrix from its CSC arrays, column by column."""
    n_rows, n_cols = (int(x) for x in group["shape"][:])
    data, indices, indptr = group["data"][:], group["indices"][:], group["indptr"][:]
    dense = np.zeros((n_rows, n_cols))
    for j in range(n_cols):
        for k in range(indptr[j], indptr[j + 1]):
            dense[indices[k], j] += data[k]
    try:
        import scipy.sparse
    except ImportError:
        return dense, "unavailable"
    rebuilt = scipy.sparse.csc_matrix((data, indices, indptr), shape=(n_rows, n_cols)).toarray()
    return dense, "same" if np.array_equal(rebuilt, dense) else "different"


def main(path):
    with h5py.File(path, "r") as f:
        out("format", [text(f.attrs["format"])])
        out("schema_version", [str(int(f.attrs["schema_version"]))])
        out("units", [text(f.attrs["units_" + k]) for k in ("length", "mass", "time", "force")])
        names = sorted(f["components"].keys())
        out("components", names)
        for name in names:
            g = f["components"][name]
            p = name + "."
            out(p + "boundary", [text(g.attrs["boundary"])])
            if "interface_grid" in g.attrs:
                out(p + "interface_grid", ints(g.attrs["interface_grid"]))
            out(p + "spin_rate", nums(g.attrs["spin_rate"]))
            for key in ("source_deck", "normalization", "creator"):
                out(p + key, [text(g.attrs[key])])

            node_ids = g["nodes/id"][:]
            xyz = g["nodes/xyz"][:]
            dofs = g["dofs"][:]
            freq = g["modes/frequency_hz"][:]
            shapes = g["modes/shapes"][:]
            assert xyz.shape == (len(node_ids), 3), xyz.shape
            assert dofs.shape[1] == 2, dofs.shape
            out(p + "shapes_dims", ints(shapes.shape))
            out(p + "nodes_id", ints(node_ids))
            out(p + "nodes_xyz", nums(xyz))
            out(p + "dofs", ints(dofs))
            out(p + "frequency_hz", nums(freq))
            out(p + "generalized_mass", nums(g["modes/generalized_mass"][:]))
            out(p + "damping", nums(g["modes/damping"][:]))
            out(p + "shapes", nums(shapes))

            mass, scipy_check = csc_to_dense(g["mass"])
            out(p + "mass_dense", nums(mass))
            out(p + "scipy_csc", [scipy_check])
            # phi^T M phi from the file alone: checks row order of shapes against the CSC matrix.
            out(p + "generalized_mass_recomputed", nums(np.diag(shapes.T @ mass @ shapes)))

            out(p + "rigid_mass", nums(g["rigid/mass"][()]))
            out(p + "rigid_cg", nums(g["rigid/cg"][:]))
            out(p + "rigid_inertia", nums(g["rigid/inertia"][:]))
            for ds in ("nodes/xyz", "modes/frequency_hz", "modes/generalized_mass", "rigid/inertia"):
                out(p + "units." + ds, [text(g[ds].attrs["units"])])

            if "participation" in g:
                for key in ("modal_force", "modal_moment", "effective_mass", "mpf"):
                    a = g["participation/" + key][:]
                    assert a.shape[0] == len(freq), (key, a.shape)
                    out(p + key, nums(a))
            if "complex_modes" in g:
                x = g["complex_modes"]
                right = x["shapes_real"][:] + 1j * x["shapes_imag"][:]
                assert right.shape == (len(dofs), len(x["frequency_hz"])), right.shape
                out(p + "complex_spin", nums(x.attrs["spin_rate"]) + nums(x["spin_axis"][:]))
                out(p + "complex_effects",
                    [str(int(x.attrs[k])) for k in ("coriolis", "softening", "stiffening")])
                out(p + "complex_frequency_hz", nums(x["frequency_hz"][:]))
                out(p + "complex_shapes_imag", nums(right.imag))
                out(p + "complex_signature", ints(x["signature"][:]))
            if "campbell" in g:
                out(p + "campbell_dims", ints(g["campbell/frequency_hz"].shape))
            if "selection" in g:
                sel = g["selection/modes"]
                out(p + "selection", ints(sel[:]))
                out(p + "criterion", [text(sel.attrs["criterion"])])
                out(p + "target", nums(sel.attrs["target"]))
                out(p + "achieved", nums(sel.attrs["achieved"]))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: h5py_reader.py DB.h5")
    main(sys.argv[1])
