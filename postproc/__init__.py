"""Post-processing of the crushable-cluster shear study (importable without YADE; never imports the YADE side).

Layers, each importing only those below it:
- base: paths, files, runfolder (the run-folder format), fragments (bond-graph labelling);
- analysis: runs (reading run folders, Study), distribution, ensemble, powerlaw, meansize_fit,
  stress_field, reference_contact, accuracy, estimates (the analysis core);
- words and the paper: text (numbers, captions, tables), paper (the paper's claims, verdict rule);
- cli (the shared command line), plotting (drawing helpers);
- studies/: what each study measures and decides, its json and its report section;
- figures/: one script per figure, drawing only;
- report (reports/<study>.md), archive (a study's committed form, results/<study>/), bench_fragments.
"""
