"""A scene file (scenes/<preset>_seed<NN>.npz): the disks, their clusters and bonds, the cell,
and the metadata of the spec that built it. Written by yade_scripts/lib/scene/scene_builder.py, read by
the runs and by the scene picture (postproc/figures/scene.py)."""
import json
from dataclasses import dataclass

import numpy as np


@dataclass
class Scene:
    positions: np.ndarray  # (n, 2) in [0, L)
    radii: np.ndarray
    masses: np.ndarray
    cluster_id: np.ndarray
    bonds: np.ndarray      # (m, 2), id1 < id2, only inside clusters
    L: float
    metadata: dict


def load_scene(path):
    with np.load(path) as data:
        return Scene(data["positions"], data["radii"], data["masses"], data["cluster_id"], data["bonds"],
                     float(data["L"]), json.loads(str(data["metadata"])))
