"""The picture of a built scene beside its file: scenes/<preset>_seed<NN>.png.

    python3 -m postproc.figures.scene SCENE.npz     (make scene, and the scene rules of a sweep)
"""
import sys
from pathlib import Path

from postproc import plotting
from postproc.base.scene_file import load_scene


def picture(scene, path):
    """Disks coloured by cluster at gamma = 0, titled with the spec; writes path's .png."""
    fig, ax = plotting.plt.subplots(figsize=(6, 6))
    spec = scene.metadata["spec"]
    plotting.draw_disks(ax, scene.positions, scene.radii, plotting.cluster_colours(scene.cluster_id), scene.L,
                        title=f"{spec['preset']} seed {spec['seed']}: {len(scene.radii)} disks in "
                              f"{int(scene.cluster_id.max()) + 1} clusters, gamma = 0")
    return plotting.save(fig, Path(path).with_suffix(""), formats=("png",))


def main(argv):
    if len(argv) != 1 or not Path(argv[0]).is_file():
        print("usage: python3 -m postproc.figures.scene SCENE.npz (an existing scene file)", file=sys.stderr)
        return 2
    for written in picture(load_scene(argv[0]), argv[0]):
        print(f"wrote {written}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
