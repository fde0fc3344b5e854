"""The set of runs that reproduces the paper (Argentina, Clerc & Soto, PRL 89, 044301):
which executable, which flags, which seeds, in which order (docs/paper.md).

Every run is a `Run`: an id (its files are named after it), the figure it serves, the
engine, and its command line without `--out`. `paper_set()` lists them in the order they
are worth running: the event-driven seeds of Figs. 3 and 4 first (the reference, and the
waiting time's spread), then the dense-nucleation scan, the DEM, the sweeps.

`--quick` runs the same commands at t_end = 100 (the paper's boxes, N = 153600) and a small equation-of-state sweep: the pipeline in minutes.
"""
from dataclasses import dataclass, field

# The DEM at its cheapest setting within 1% of hard disks in the tall box (bench/README.md):
# contacts that leave on the hard disks' trajectory, t_c = 0.08, 5 steps per contact.
DEM_FLAGS = ["--contact-law", "matched", "--tc", "0.08", "--steps-per-contact", "5"]

# The paper's wide box; the dense-nucleation scan keeps N and Ly and lowers n0 (Lx grows).
PAPER_N = 153600
PAPER_LY = 100
T_END = 100000.0

# The n0 of the dense-nucleation scan at q = 0.02: the dilute side of the equation of state
# (lower spinodal 0.043, Maxwell density 0.074 at Ly = 100, docs/scenes.md) and beyond;
# 0.035 between the densest that did not nucleate within t = 1e5 and the thinnest that did.
DENSE_N0 = [0.02, 0.03, 0.035, 0.04, 0.05, 0.06, 0.08, 0.10]
QUICK_DENSE_N0 = [0.03, 0.06]
# The DEM's dense-nucleation run: inside the band where the event-driven engine nucleated
# dense regions early (n0 = 0.06: at t = 2800, docs/paper.md), so that a DEM run stopped
# long before t = 1e5 still holds nucleation and regions to compare.
DEM_DENSE_N0 = 0.06

# Core-seconds per simulated time unit over a whole run to t = 1e5 on the 2-core Zen 5
# EPYC, for the ETA of runs not yet started (a running run's own rate replaces it): the
# event-driven runs of Figs. 3 and 4 took 0.079 and 0.068 (docs/paper.md, "Run times");
# the DEM's 0.106 wall seconds on 2 threads over a run's first 1500 time units.
NOMINAL_CORE_SECONDS_PER_TIME = {"ed": 0.075, "dem": 0.21}


@dataclass
class Run:
    id: str
    figure: str          # fig3, fig4, dense, fig5
    engine: str          # ed or dem
    program: str         # executable under build/bin
    flags: list          # the command line after the program, without --out
    seed: int = 1
    n0: float = 0.0      # the dense scan's density (0 elsewhere)
    t_end: float = T_END
    cores: int = 1       # cores it keeps busy (DEM threads, a sweep's --jobs)
    eos: bool = False    # a shaker-eos sweep (its own resume and summary)
    particles: int = PAPER_N
    notes: dict = field(default_factory=dict)

    def command(self, bin_dir, out):
        return [f"{bin_dir}/{self.program}", *self.flags, "--out", out]


def scene_run(figure, program, engine, seed, cores, t_end, extra=()):
    flags = ["--preset", "paper", "--engine", engine, "--seed", str(seed)]
    if engine == "dem":
        flags += DEM_FLAGS + ["--threads", str(cores)]
    if t_end != T_END:
        flags += ["--t-end", f"{t_end:g}", "--t-equil", f"{min(1000.0, t_end / 2):g}"]
    flags += list(extra)
    run_id = f"{figure}-{engine}-seed{seed}"
    return Run(run_id, figure, engine, program, flags, seed=seed, t_end=t_end, cores=cores if engine == "dem" else 1)


def dense_run(n0, engine, seed, cores, t_end):
    r = scene_run("dense", "shaker-dense-nucleation", engine, seed, cores, t_end, ["--n0", f"{n0:g}"])
    r.id = f"dense-n{n0:g}-{engine}-seed{seed}"
    r.n0 = n0
    return r


def eos_runs(jobs, quick):
    """Fig. 5a-b: the narrow-box sweep of the paper's preset (the critical point), and the
    same box at the wide runs' q = 0.01 and 0.02 for the lever rule (their coexistence
    densities beside the wide boxes' phases), with both engines; and, with both, the
    densities around the upper spinodal at q = 0.01, where Fig. 4's n0 = 0.15 lies."""
    j = ["--jobs", str(jobs)]
    box = ["--lx", "20", "--ly", "100"]
    if quick:
        toy = ["--seeds", "2", "--collisions", "200", "--transient", "50", "--block", "100", "--pxx-error", "0"]
        fig5 = ["--engine", "ed", *box, "--q", "0.0032", "0.007", "--n0", "0.1", "0.15", "0.2", *toy]
        lever_q, lever_dem_q = ["0.02"], ["0.02"]
        points = ["--n0", "0.05", "0.1", "0.15", *toy]
        spinodal_q = "0.02"
        near = ["--n0", "0.12", "0.14", "0.16", "0.18", "0.2", *toy]
    else:
        fig5 = ["--preset", "paper", "--engine", "ed"]
        # The DEM's own equation of state at Fig. 4's q alone, at its 1% setting: where its
        # loop puts the spinodals says whether n0 = 0.15 is as unstable for it as for the
        # hard disks.
        lever_q, lever_dem_q = ["0.01", "0.02"], ["0.01"]
        n0 = [f"{0.025 * k:g}" for k in range(1, 19)]  # 0.025 to 0.45: both coexisting densities at q = 0.02
        measure = ["--collisions", "20000", "--transient", "500", "--block", "2000", "--pxx-error", "0"]
        points = ["--n0", *n0, "--seeds", "4", *measure]
        # The upper spinodal at Fig. 4's q, from the densities around it alone, 8 seeds
        # each: the wide sweep's fit moves it across n0 = 0.15 with its degree, while
        # these points place the minimum of p_xx(n0) themselves, to within 0.01.
        spinodal_q = "0.01"
        near = ["--n0", *[f"{0.01 * k:g}" for k in range(12, 20)], "--seeds", "8", *measure]
    lever = ["--engine", "ed", *box, "--q", *lever_q, *points]
    lever_dem = ["--engine", "dem", *DEM_FLAGS, *box, "--q", *lever_dem_q, *points]
    spinodal = [*box, "--q", spinodal_q, *near, "--degree", "3"]
    return [Run("fig5-ed", "fig5", "ed", "shaker-eos", fig5 + j, cores=jobs, eos=True, particles=0),
            Run("lever-ed", "lever", "ed", "shaker-eos", lever + j, cores=jobs, eos=True, particles=0),
            Run("lever-dem", "lever", "dem", "shaker-eos", lever_dem + j, cores=jobs, eos=True, particles=0),
            Run("spinodal-ed", "spinodal", "ed", "shaker-eos", ["--engine", "ed", *spinodal] + j, cores=jobs,
                eos=True, particles=0),
            Run("spinodal-dem", "spinodal", "dem", "shaker-eos", ["--engine", "dem", *DEM_FLAGS, *spinodal] + j,
                cores=jobs, eos=True, particles=0)]


def paper_set(jobs, quick=False, ed_seeds=2, dem_seeds=1, dense_seeds=1):
    """Every run of the set, in the order worth running."""
    t_end = 100.0 if quick else T_END
    dem_cores = max(1, min(jobs, 2))
    scenes = [("fig3", "shaker-bubble"), ("fig4", "shaker-coarsening")]
    runs = []
    for seed in range(1, ed_seeds + 1):
        runs += [scene_run(fig, prog, "ed", seed, 1, t_end) for fig, prog in scenes]
    for seed in range(1, dense_seeds + 1):
        runs += [dense_run(n0, "ed", seed, 1, t_end) for n0 in (QUICK_DENSE_N0 if quick else DENSE_N0)]
    for seed in range(1, dem_seeds + 1):
        runs += [scene_run(fig, prog, "dem", seed, dem_cores, t_end) for fig, prog in scenes]
        runs.append(dense_run(DEM_DENSE_N0, "dem", seed, dem_cores, t_end))
    runs += eos_runs(jobs, quick)
    for r in runs:
        if r.figure == "dense":
            r.particles = PAPER_N
    return runs
