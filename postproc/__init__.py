"""Post-processing of the crushable-cluster shear study (importable without YADE; never imports the YADE side).

Layers, each importing only its own and those below it (tests/test_layers.py):
- base/ (what the YADE side uses too, and all it may import of postproc): paths, files,
  runfolder (the run-folder format), scene_file, fragments (bond-graph labelling),
  reference_contact (the independent collision integration), collisions (the impact rows);
- analysis, postproc's top-level modules: runs (reading run folders, Study), distribution,
  ensemble, powerlaw, meansize_fit, stress_field, accuracy, estimates (the analysis core);
- words and the paper: text (numbers, captions, tables), paper (the paper's claims, verdict rule);
- cli (the shared command line), plotting (drawing helpers), archive (a study's committed form);
- studies/: what each study measures and decides, its json and its report section;
- figures/: one script per figure, drawing only;
- report (reports/<study>.md) and the study command (study.py), on top;
- bench/: the benchmarks of this side (make bench-figures, make bench-fragments), above all;
- synthetic_study: run folders with exactly known values, for the tests and bench/figures.
"""
