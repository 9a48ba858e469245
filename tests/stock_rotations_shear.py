"""yade_scripts/shear.py with YADE's default Ig2_Sphere_Sphere_ScGeom6D (updateRotations on),
the reference of tests/test_speed_changes.py: yade -n -x tests/stock_rotations_shear.py RUN.toml"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts import shear  # noqa: E402
from yade_scripts.lib.law import contact_law  # noqa: E402

stock = contact_law.Ig2_Sphere_Sphere_ScGeom6D
contact_law.Ig2_Sphere_Sphere_ScGeom6D = lambda **keys: stock(**dict(keys, updateRotations=True))
shear.main()
