"""Vibrations of a scene's bond network: its highest frequency bounds the time step.

numpy/scipy only (no YADE), so that a run file can be checked against its scene
before the engine starts (yade_scripts/run_config.py).
"""
import math
from types import SimpleNamespace

import numpy as np
from scipy.sparse import coo_matrix, diags
from scipy.sparse.linalg import eigsh


def load_scene_arrays(path):
    """What the bond network needs of a scene file (scene_builder's .npz), without YADE."""
    with np.load(path) as data:
        return SimpleNamespace(positions=data["positions"], radii=data["radii"], masses=data["masses"],
                               bonds=data["bonds"], L=float(data["L"]))


def bond_network_dynamical_matrix(scene, material):
    """M^-1/2 K M^-1/2 of a scene's bonds: normal (kn) and tangential (kt, with disk
    rotation) springs; degrees of freedom x, y, theta per disk; masses and m r^2/2.

    Undamped; bond dashpots proportional to these springs damp each mode by
    zeta = beta omega / 2 (bond_network_critical_dt). Unbonded contacts are left
    out (none at the start: clusters are placed apart).
    """
    pos, radii, mass = scene.positions, scene.radii, scene.masses
    i, j = scene.bonds[:, 0], scene.bonds[:, 1]
    branch = pos[j] - pos[i]
    branch -= scene.L * np.round(branch / scene.L)
    normal = branch / np.linalg.norm(branch, axis=1)[:, None]
    tangent = np.column_stack([-normal[:, 1], normal[:, 0]])
    zeros = np.zeros(len(i))
    # Each spring stretches by B . u, B given as (dof indices, coefficients) pairs;
    # the contact point of i moves by r_i theta_i t, that of j by -r_j theta_j t.
    springs = (
        (material.kn, [(3 * i, -normal[:, 0]), (3 * i + 1, -normal[:, 1]), (3 * i + 2, zeros),
                       (3 * j, normal[:, 0]), (3 * j + 1, normal[:, 1]), (3 * j + 2, zeros)]),
        (material.kt, [(3 * i, -tangent[:, 0]), (3 * i + 1, -tangent[:, 1]), (3 * i + 2, -radii[i]),
                       (3 * j, tangent[:, 0]), (3 * j + 1, tangent[:, 1]), (3 * j + 2, -radii[j])]),
    )
    rows, cols, values = [], [], []
    for stiffness, stretch in springs:  # K += k B^T B
        for dof_a, coef_a in stretch:
            for dof_b, coef_b in stretch:
                rows.append(dof_a)
                cols.append(dof_b)
                values.append(stiffness * coef_a * coef_b)
    n_dof = 3 * len(radii)
    stiffness_matrix = coo_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                                  shape=(n_dof, n_dof)).tocsr()
    inertia = np.array([material.disk_inertia(m, r) for m, r in zip(mass, radii)])
    inverse_sqrt_mass = diags(1.0 / np.sqrt(np.column_stack([mass, mass, inertia]).ravel()))
    return inverse_sqrt_mass @ stiffness_matrix @ inverse_sqrt_mass


def damped_critical_dt(omega, zeta):
    """Leapfrog with a half-step dashpot: dt_c = (2/omega)(sqrt(1 + zeta^2) - zeta)."""
    return 2.0 / omega * (math.sqrt(1.0 + zeta ** 2) - zeta)


def bond_network_critical_dt(scene, material, dashpot_ratio=0.0):
    """Critical dt of the bond network, and how many disks its fastest mode involves
    (participation number: 1 / sum of squared shares of the mode's norm).

    dashpot_ratio beta = eta / k of the bonds' dashpots (0: none, the stock bonds).
    A damping matrix beta K damps each mode by zeta = beta omega / 2, and the
    half-step dashpot's limit (2/omega)(sqrt(1 + zeta^2) - zeta) falls with omega,
    so the fastest mode sets it: 2/omega_max without dashpots.
    """
    if len(scene.bonds) == 0:  # no network: the contacts alone set the limit
        return {"dt": math.inf, "omega": 0.0, "zeta": 0.0, "bonds_per_disk": 0.0, "fastest_mode_disks": 0.0,
                "disks": len(scene.radii), "formula": "no bonds"}
    values, vectors = eigsh(bond_network_dynamical_matrix(scene, material), k=1, which="LA")
    omega_max = math.sqrt(float(values[0]))
    zeta = 0.5 * dashpot_ratio * omega_max
    share = np.sum(vectors[:, 0].reshape(-1, 3) ** 2, axis=1)
    formula = "2/omega_max of the bond network (kn, kt with rotation; masses and m r^2/2)"
    if dashpot_ratio:
        formula = ("(2/omega_max)(sqrt(1+zeta^2)-zeta), zeta = beta omega_max / 2, of the bond network with "
                   f"dashpots eta = beta k, beta = {dashpot_ratio:g}")
    return {"dt": damped_critical_dt(omega_max, zeta), "omega": omega_max, "zeta": zeta,
            "bonds_per_disk": 2 * len(scene.bonds) / len(scene.radii),
            "fastest_mode_disks": float(1.0 / np.sum(share ** 2)), "disks": len(scene.radii), "formula": formula}
