"""LAMMPS as a throughput peer: our scene in LAMMPS's closest model, timed in its own process.

A benchmark peer only (make bench-throughput): nothing of the study needs LAMMPS. It is
installed by `setup_venv` into a throw-away venv made with the machine's default
(pyenv) python3, never /usr/bin/python3's site: `pip install "lammps[mpi]"` (the
unofficial PyPI wheel, which brings its own MPICH; LD_LIBRARY_PATH=<venv>/lib lets
its liblammps find libmpi). Any failure there is a reason to skip, recorded as such.

Two halves:
- on the YADE side (numpy): `write_data` exports a scene (.npz of scene_builder) to a
  LAMMPS data file (atom_style bpm/sphere: id, molecule = cluster, type, diameter,
  density, x y z; velocities of the run's rigid_clusters start; the scene's bonds)
  and `write_input` the input script;
- in the venv (stdlib + lammps only): `python lammps_peer.py serve INPUT` reads
  commands on stdin, one per line: `run N` clears LAMMPS, reads INPUT (the scene
  at gamma 0, as each YADE block starts from it) and runs N steps; it answers one JSON
  line with LAMMPS's own loop time (the log's "Loop time of"), the wall time of the
  run command (setup included), the process's CPU seconds over it, and the intact
  bonds at its start and end. So the caller can put
  LAMMPS blocks between its YADE blocks (interleaved timing).

The LAMMPS model (measured facts of the wheel 2025.7.22: packages BPM and GRANULAR,
atom_style bpm/sphere, bond_style bpm/rotational, fix nve/bpm/sphere; the mass of
a finite-size atom is density times the *sphere* volume pi d^3/6 even with
`dimension 2`, so each atom's density is its disk mass over that volume: mass 1 for
d = 1, 1.96 for d = 1.4, as in our scenes):
- shear: a 2D periodic triclinic box, `fix deform xy erate gamma_dot remap v flip yes`:
  an atom crossing y carries the box's velocity jump (Lees-Edwards-like), as YADE's
  periodic cell with velGrad and homoDeform 2; velocities start as our run's
  rigid_clusters start (each cluster in the flow at its centre, spinning at -gamma_dot/2);
  the run default dt; neighbour skin 0.1 d (YADE's verletDist 0.1 d), rebuilt when needed.
- contacts (unbonded): `pair_style granular`, hooke kn = 1 with a normal dashpot
  eta_n = 1 sqrt(m kn) for every pair (`damping velocity`; ours: FrictViscoPhys with
  betan per size, eta_n exact for equal sizes and within 1.4 % for mixed pairs), not
  clamped at zero (as ours); tangential `linear_history` kt = 1, mu = 0.3, no tangential
  dashpot (x_gamma_t = 0, as frictvisco; paper_dashpots has one). Same in both.
- bonds: `bond_style bpm/rotational` with Kr = kn, Ks = kt, no bending or twisting
  springs (Kt = Kb = 0: ours have no moment law either), no bond dashpots (as our
  default frictvisco; bond_dashpots adds them in Python, LAMMPS would for free). Differs:
  (1) its springs are relative to the bond's initial length r0, so a bond starts
  unloaded; ours pull from contact (Fn = kn * gap at a gap < u d_ij), so our 1-2 % of
  bonds at gaps above Fn0/kn break in the first steps, LAMMPS's do not; (2) its shear
  spring is the total tangential displacement from the reference orientations of both
  atoms, ours is incremental; (3) its breakage rule is fr/Fcr + |fs|/Fcs (+ torque
  terms, zero here) >= 1 with fr counted in tension only, and `smooth no`: in tension
  that is our |Ft| >= Ft0 (1 + Fn/Fn0) (Fn < 0), in compression LAMMPS's shear
  strength stays Ft0 while ours grows with Fn (the paper's Eq. 3); (4) a broken bond is
  a contact at once there (special_bonds lj 0 1 1, updated by BPM); ours is handed to
  the unbonded law at the next broken-bond check (every 20 steps); (5) disk inertia:
  fix nve/bpm/sphere `disc` (m r^2 / 2, as ours).
The peer is for cost, not for physics: the same scene, contact counts and neighbour
work; the breakage differences change how many bonds are left over a long run, and
`intact_bonds` in the answer shows by how much over a block.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

WHEEL = "lammps[mpi]"
MODEL_SUMMARY = (
    "LAMMPS peer (lammps_peer.py): 2D periodic triclinic box, fix deform xy erate remap v (Lees-Edwards-like), "
    "rigid_clusters start, the run default dt, skin 0.1 d; pair granular hooke kn=1, eta_n=1 (damping velocity, unclamped), "
    "tangential linear_history kt=1, mu=0.3, no tangential dashpot (as frictvisco); bond bpm/rotational Kr=kn, Ks=kt, "
    "no bending/twisting springs, no bond dashpots, smooth no. Differs from ours: bonds unloaded at their initial "
    "length (ours pull from contact: gaps above Fn0/kn break at once), total (not incremental) shear spring, "
    "breakage fr/Fcr + |fs|/Fcs >= 1 with fr in tension only (ours: |Ft| >= Ft0 (1 + Fn/Fn0), stronger in "
    "compression), a broken bond is a contact at once (ours: at the next 20-step check).")
NEEDED_PACKAGES = ("BPM", "GRANULAR")
NEEDED_STYLES = (("atom", "bpm/sphere"), ("bond", "bpm/rotational"), ("pair", "granular"),
                 ("fix", "nve/bpm/sphere"), ("fix", "deform"), ("compute", "nbond/atom"))
SKIN = 0.1  # d: YADE's collider verletDist in our default variant


# -- the venv (run from any python: stdlib only) ---------------------------------------
def base_python():
    """The machine's default python3 (pyenv's), not Debian's /usr/bin/python3 whose
    site YADE uses; None if there is none."""
    pyenv = shutil.which("pyenv")
    if pyenv:
        found = subprocess.run([pyenv, "which", "python3"], capture_output=True, text=True)
        if found.returncode == 0 and found.stdout.strip():
            return found.stdout.strip()
    for candidate in (shutil.which("python3", path=os.environ.get("PATH", "")),):
        if candidate and Path(candidate).resolve() != Path("/usr/bin/python3").resolve():
            return candidate
    return None


def venv_env(venv):
    """The environment of the venv's python: its lib/ first on LD_LIBRARY_PATH (libmpi)."""
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = os.pathsep.join(p for p in (str(Path(venv) / "lib"), env.get("LD_LIBRARY_PATH")) if p)
    for key in ("PYTHONPATH", "PYTHONHOME"):  # YADE's Debian paths must not leak into the venv's python
        env.pop(key, None)
    env["OMP_NUM_THREADS"] = "1"
    return env


def check_lammps(python, env):
    """None if the venv's lammps module loads and has what the peer needs, else the reason."""
    probe = ("import json, lammps\n"
             "l = lammps.lammps(cmdargs=['-screen', 'none', '-log', 'none'])\n"
             f"packages = {list(NEEDED_PACKAGES)!r}\nstyles = {[list(s) for s in NEEDED_STYLES]!r}\n"
             "print(json.dumps({'version': l.version(), 'missing_packages': [p for p in packages if not l.has_package(p)],"
             " 'missing_styles': [' '.join(s) for s in styles if not l.has_style(*s)]}))\n")
    result = subprocess.run([python, "-c", probe], capture_output=True, text=True, env=env, timeout=120)
    if result.returncode != 0:
        return None, f"the lammps module does not load: {(result.stderr.strip().splitlines() or ['?'])[-1]}"
    info = json.loads(result.stdout.strip().splitlines()[-1])
    if info["missing_packages"] or info["missing_styles"]:
        return info, f"the wheel lacks {', '.join(info['missing_packages'] + info['missing_styles'])}"
    return info, None


def setup_venv(venv, log=sys.stderr):
    """Make venv (if missing) and pip install the wheel into it. Returns (python, info,
    None) or (None, info, reason) with the reason it cannot be used."""
    venv = Path(venv)
    python = venv / "bin" / "python"
    env = venv_env(venv)
    if not python.exists():
        base = base_python()
        if base is None:
            return None, None, "no python3 other than /usr/bin/python3 to make the venv with"
        print(f"lammps: making {venv} with {base}", file=log, flush=True)
        made = subprocess.run([base, "-m", "venv", str(venv)], capture_output=True, text=True)
        if made.returncode != 0:
            return None, None, f"python3 -m venv failed: {made.stderr.strip()[-300:]}"
    info, reason = check_lammps(str(python), env)
    if reason is None:
        return str(python), info, None
    print(f'lammps: pip install "{WHEEL}" into {venv}', file=log, flush=True)
    try:
        pip = subprocess.run([str(python), "-m", "pip", "install", "-q", WHEEL], capture_output=True, text=True,
                             env=env, timeout=1800)
    except subprocess.TimeoutExpired:
        return None, None, f'pip install "{WHEEL}" took more than 30 min'
    if pip.returncode != 0:
        tail = (pip.stderr.strip() or pip.stdout.strip()).splitlines()[-3:]
        return None, None, f'pip install "{WHEEL}" failed: {" | ".join(tail)}'
    info, reason = check_lammps(str(python), env)
    return (None, info, reason) if reason else (str(python), info, None)


# -- the scene, exported (YADE side: numpy) -------------------------------------------
def sphere_density(mass, diameter):
    """The density LAMMPS needs for this mass: it uses the sphere volume, also in 2D."""
    return mass / (math.pi * diameter ** 3 / 6.0)


def write_data(scene, path, rate, start="rigid_clusters"):
    """scene (scene_builder.Scene) -> a LAMMPS data file (atom_style bpm/sphere), at rest or
    with the run's rigid_clusters velocities at shear rate `rate`. Returns the path."""
    import numpy as np

    L = scene.L
    pos = np.asarray(scene.positions, dtype=float) % L
    d = 2.0 * np.asarray(scene.radii, dtype=float)
    masses = np.asarray(scene.masses, dtype=float)
    n, bonds = len(d), np.asarray(scene.bonds, dtype=np.int64).reshape(-1, 2)
    if start == "rigid_clusters":
        centres = np.asarray(scene.metadata["cluster_centres"])
        offset = pos - centres[scene.cluster_id]
        offset -= L * np.round(offset / L)
        vel = np.column_stack([rate * pos[:, 1] - 0.5 * rate * offset[:, 1], -0.5 * rate * offset[:, 0]])
        spin = np.full(n, -0.5 * rate)
    elif start == "rest":
        vel, spin = np.zeros((n, 2)), np.zeros(n)
    else:
        raise ValueError(f"start {start!r}: the peer knows rigid_clusters and rest")
    lines = [f"LAMMPS data of {Path(str(scene.metadata.get('source', 'scene'))).name}: "
             f"{n} disks, {len(bonds)} bonds (yade_scripts/lib/bench/lammps_peer.py)", "",
             f"{n} atoms", f"{len(bonds)} bonds", "1 atom types", "1 bond types", "",
             f"0 {L!r} xlo xhi", f"0 {L!r} ylo yhi", "-0.5 0.5 zlo zhi", "0 0 0 xy xz yz", "",
             "Atoms # bpm/sphere", ""]
    # id molecule type diameter density x y z
    lines += [f"{i + 1} {int(scene.cluster_id[i]) + 1} 1 {d[i]!r} {sphere_density(masses[i], d[i])!r} "
              f"{pos[i, 0]!r} {pos[i, 1]!r} 0" for i in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} {vel[i, 0]!r} {vel[i, 1]!r} 0 0 0 {spin[i]!r}" for i in range(n)]
    if len(bonds):
        lines += ["", "Bonds", ""]
        lines += [f"{k + 1} 1 {int(a) + 1} {int(b) + 1}" for k, (a, b) in enumerate(bonds)]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def input_script(data, rate, dt, material, dashpots=False, skin=SKIN):
    """The LAMMPS input for the exported scene (see the module's docstring for the model).
    dashpots: bond dashpots and the contacts' tangential dashpot (as paper_dashpots).
    skin: the neighbour skin in d; 0.1 is our collider's, but in a large sheared box the
    top disks move 0.037 d per step (paper scene), so LAMMPS then rebuilds every step:
    0.3 gave it 1.6x more disk-steps per core there, 0.5 1.8x (same bonds broken)."""
    m = material
    gamma_n, gamma_s = (m.eta_n, m.eta_t) if dashpots else (0.0, 0.0)
    x_gamma_t = m.eta_t / m.eta_n if dashpots else 0.0
    return f"""# LAMMPS peer of our shear run (yade_scripts/lib/bench/lammps_peer.py)
dimension 2
units lj
atom_style bpm/sphere
boundary p p p
newton on off
comm_modify vel yes cutoff {2.0 * m.diameter_large * (1 + m.u) + skin:.6g}
special_bonds lj 0.0 1.0 1.0 coul 1.0 1.0 1.0
read_data {data} extra/special/per/atom 20
pair_style granular
pair_coeff * * hooke {m.kn:.6g} {m.eta_n:.6g} tangential linear_history {m.kt:.6g} {x_gamma_t:.6g} {m.mu:.6g} damping velocity
bond_style bpm/rotational smooth no
# Kr Ks Kt Kb Fcr Fcs Tct Tcb gamma_n gamma_s gamma_r gamma_t
bond_coeff 1 {m.kn:.6g} {m.kt:.6g} 0 0 {m.Fn0:.6g} {m.Ft0:.6g} 1e30 1e30 {gamma_n:.6g} {gamma_s:.6g} 0 0
neighbor {skin:.6g} bin
neigh_modify every 1 delay 0 check yes
fix integrate all nve/bpm/sphere disc
fix plane all enforce2d
fix shear all deform 1 xy erate {rate:.10g} remap v flip yes
compute nb all nbond/atom
compute intact all reduce sum c_nb
timestep {dt:.6g}
thermo_style custom step c_intact
thermo_modify norm no
thermo 0
"""


def write_input(path, data, rate, dt, material, dashpots=False, skin=SKIN):
    Path(path).write_text(input_script(data, rate, dt, material, dashpots, skin))
    return Path(path)


LOG_FIELDS = {"loop_s": (r"Loop time of ([0-9.eE+-]+) on \d+ procs", float),
              "procs": (r"Loop time of [0-9.eE+-]+ on (\d+) procs", int),
              "cpu_use_percent": (r"([0-9.]+)% CPU use", float),
              "neighbor_builds": (r"Neighbor list builds = (\d+)", int)}


def read_log(log_text):
    """LAMMPS's own account of its last run: loop time, procs, CPU use, neighbour builds."""
    found = {}
    for key, (pattern, kind) in LOG_FIELDS.items():
        values = re.findall(pattern, log_text)
        found[key] = kind(values[-1]) if values else None
    return found


class Peer:
    """The LAMMPS server process in the venv; `block(n)` times one block of n steps."""

    def __init__(self, python, input_path, workdir):
        self.workdir = Path(workdir)
        venv = Path(python).parent.parent
        self.process = subprocess.Popen([python, str(Path(__file__).resolve()), "serve", str(input_path)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        text=True, cwd=self.workdir, env=venv_env(venv))

    def block(self, steps):
        self.process.stdin.write(f"run {int(steps)}\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"the LAMMPS peer stopped: {self.process.stderr.read()[-2000:]}")
        answer = json.loads(line)
        if "error" in answer:
            raise RuntimeError(f"LAMMPS: {answer['error']}")
        return answer

    def close(self):
        if self.process.poll() is None:
            self.process.stdin.close()
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()


# -- the server (venv side: stdlib + lammps) ---------------------------------------------
def serve(input_path):
    import lammps

    blocks = 0
    for line in sys.stdin:
        words = line.split()
        if not words:
            continue
        try:
            if words[0] != "run":
                raise ValueError(f"unknown command {line.strip()!r}")
            steps = int(words[1])
            log = Path(f"lammps_block{blocks}.log")
            lmp = lammps.lammps(cmdargs=["-screen", "none", "-log", str(log)])
            lmp.file(str(input_path))
            lmp.command("run 0 post no")
            intact_start = lmp.extract_compute("intact", 0, 0)
            start, cpu_start = time.perf_counter(), time.process_time()
            lmp.command(f"run {steps} post yes")
            wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
            intact = lmp.extract_compute("intact", 0, 0)
            atoms = lmp.get_natoms()
            lmp.close()
            answer = dict(read_log(log.read_text()), steps=steps, atoms=atoms, wall_s=wall, cpu_s=cpu,
                          intact_bonds_start=intact_start / 2.0, intact_bonds=intact / 2.0)
            log.unlink()
            blocks += 1
        except Exception as error:  # answered, so that the caller can report it
            answer = {"error": f"{type(error).__name__}: {error}"}
        print(json.dumps(answer), flush=True)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "serve":
        serve(sys.argv[2])
    else:
        print("usage: python lammps_peer.py serve INPUT  (in the LAMMPS venv; see the docstring)", file=sys.stderr)
        sys.exit(2)
