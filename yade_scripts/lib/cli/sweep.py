"""sweep: the library side of yade_scripts/sweep.py.

    python3 yade_scripts/sweep.py makefile TABLE   # runs/<study>/sweep.mk for make -j
    python3 yade_scripts/sweep.py sbatch TABLE     # runs/<study>/sweep.sbatch, a SLURM job array
    python3 yade_scripts/sweep.py summary TABLE    # done / failed / missing, exit 1 unless all done
    python3 yade_scripts/sweep.py names TABLE      # the run folder names, one per line
    python3 yade_scripts/sweep.py plan TABLE results/throughput.json   # runs, steps, core-hours, disk
"""
import sys

from yade_scripts.lib.sweeps import dt_check, executors, planner, tables


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    commands = ("makefile", "sbatch", "summary", "plan", "names")
    if len(argv) < 2 or argv[0] not in commands or (argv[0] == "plan" and len(argv) < 3):
        print(f"usage: python3 yade_scripts/sweep.py {{{','.join(commands)}}} TABLE "
              "[plan: results/throughput.json, or one number in disk-steps/s]", file=sys.stderr)
        return 2
    command, table = argv[0], argv[1]
    try:
        if command in ("makefile", "sbatch", "plan"):
            for flag in dt_check.flags(table):       # a time step the time-step studies found inadequate
                print(f"sweep: {flag}", file=sys.stderr)
        if command == "makefile":
            print(executors.write_makefile(table))
        elif command == "sbatch":
            print(executors.write_sbatch(table))
        elif command == "summary":
            return 0 if executors.summary(table) else 1
        elif command == "names":
            print("\n".join(line.name for line in tables.parse_table(table)))
        else:
            try:
                throughput = float(argv[2])
            except ValueError:
                throughput = argv[2]
            planner.plan(table, throughput)
    except (tables.TableError, planner.ThroughputError) as error:
        print(f"sweep: {error}", file=sys.stderr)
        return 2
    return 0
