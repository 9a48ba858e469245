"""Every figure of a study: python3 -m postproc.figures.all runs/<study> [--figures DIR] [--finished-only] [--preset P].

Prints each file written and the seconds each figure took. A figure that
cannot be made from the study (e.g. no snapshot at the strain it needs) is
reported and the others still run; the exit status is then 1. A study of several
scenes is drawn one scene at a time (--preset; by default the scene with the most runs).
"""
import sys

from postproc.figures import (common, fig2_snapshots, fig3_mean_fragment_size, fig4_fragment_distribution,
                              fig5_stress_field, fig6_shear_stress)

FIGURES = (fig2_snapshots, fig3_mean_fragment_size, fig4_fragment_distribution, fig5_stress_field,
           fig6_shear_stress)


def main(argv=None):
    args = common.parser(__doc__.splitlines()[0]).parse_args(argv)
    shared = [args.study] + (["--figures", args.figures] if args.figures else []) + \
             (["--finished-only"] if args.finished_only else []) + (["--preset", args.preset] if args.preset else [])
    written, failed = [], []
    with common.Timer() as total:
        for module in FIGURES:
            with common.Timer() as t:
                try:
                    paths = module.main(shared)
                except SystemExit as stop:
                    failed.append((module.STEM, stop))
                    print(f"{module.STEM}: not made: {stop}")
                    continue
            written.extend(paths)
            for path in paths:
                print(f"wrote {path}")
            print(f"{module.STEM}: {t.seconds:.1f} s")
    print(f"all figures: {len(written)} files in {total.seconds:.1f} s"
          + (f"; {len(failed)} figure(s) not made" if failed else ""))
    if failed and __name__ == "__main__":
        sys.exit(1)
    return written


if __name__ == "__main__":
    main()
