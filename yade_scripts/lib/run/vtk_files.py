"""A snapshot as a legacy ASCII VTK file (POLYDATA, one vertex per disk) for ParaView.

Written from the snapshot's arrays (postproc.base.runfolder.SNAPSHOT_KEYS), so that
the VTK file shows exactly what the snapshot holds: positions in the
Lees-Edwards square, radius, initial cluster, fragment, velocities and spin.
"""
import io

import numpy as np

from postproc.base.files import write_text_atomic

SCALARS = (("radius", "radii", "double"), ("cluster_id", "cluster_id", "int"), ("fragment_id", "fragment_id", "int"),
           ("angular_velocity", "angular_velocities", "double"))
VECTORS = (("velocity", "velocities"), ("fluctuation_velocity", "fluctuation_velocities"))


def _planar(vectors):
    return np.column_stack([vectors, np.zeros(len(vectors))])


def vtk_text(arrays, title):
    n = len(arrays["radii"])
    out = io.StringIO()
    out.write(f"# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA\nPOINTS {n} double\n")
    np.savetxt(out, _planar(arrays["positions"]), fmt="%.17g")
    out.write(f"VERTICES {n} {2 * n}\n")
    np.savetxt(out, np.column_stack([np.ones(n, dtype=np.int64), np.arange(n)]), fmt="%d")
    out.write(f"POINT_DATA {n}\n")
    for name, key, kind in SCALARS:
        out.write(f"SCALARS {name} {kind} 1\nLOOKUP_TABLE default\n")
        np.savetxt(out, np.asarray(arrays[key]), fmt="%d" if kind == "int" else "%.17g")
    for name, key in VECTORS:
        out.write(f"VECTORS {name} double\n")
        np.savetxt(out, _planar(arrays[key]), fmt="%.17g")
    return out.getvalue()


def write_vtk(path, arrays, title):
    """Write the file atomically (a killed run leaves no half-written VTK file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_text_atomic(path, vtk_text(arrays, title))
