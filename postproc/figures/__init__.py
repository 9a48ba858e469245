"""One script per figure; each only draws, from run folders (postproc.estimates) or a study's json (postproc/studies/)."""
