"""yade_scripts/shear.py without the plugin's SceneCompactor after loads, the reference of
tests/test_plugin.py's compaction test: yade -n -x tests/no_compaction_shear.py RUN.toml"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts import shear  # noqa: E402
from yade_scripts.lib.run import shear_run  # noqa: E402

shear_run.compact_scene = lambda: False
shear.main()
