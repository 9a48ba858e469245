"""What both sides use (the YADE side imports nothing else of postproc): paths, files, the run-folder and scene-file formats, fragments, the reference collision integration, the impact rows."""
