# vivnes configuration: every model choice of docs/model.md is a key here.
# Source of each value: "paper" (the paper states it), or "ASSUMED" (the paper is silent;
# the decision and its reasoning are in docs/model.md §6). Edit a value and rerun `snakemake -j2 all`: only the jobs
# that use it rerun.

physics:             # structure, fluid, wake oscillator (SI units)
  m: 0.044           # kg/m, cylinder mass per unit length (paper, after Dai et al. 2017)
  omega0: 62.8       # rad/s, sqrt(k/m) of the bare cylinder; k is fixed for every m_r (paper)
  zeta: 0.0013       # structural damping ratio, held for every m_r (paper)
  rho: 1.225         # kg/m^3, air (paper)
  D: 0.03            # m, cylinder diameter (ASSUMED: the paper never gives D)
  C_D: 1.2           # mean sectional drag coefficient (paper)
  C_L0: 0.3          # lift coefficient of the fixed cylinder (paper)
  St: 0.2            # Strouhal number (paper)
  lam: 0.24          # van der Pol lambda (paper)
  A0: 15.0           # acceleration coupling A_0 (paper)

run:                 # integrator and initial state (paper, Sec. 3, unless marked)
  tau_end: 2000.0    # dimensionless end time (paper)
  dt: 0.1            # RK4 step in tau (paper: "Runge-Kutta", dtau = 0.1)
  tau_permanent: 1000.0   # start of the permanent regime (paper)
  initial: {eta0: 0.01, eta_dot0: 0.0, theta0: 1.5707963267948966, theta_dot0: 0.0, q0: 0.0, q_dot0: 0.0}
  max_peaks: 512     # eta maxima kept per point (ASSUMED; all are counted)
  blowup_bound: 1.0e+6  # |state| beyond this counts as blow-up (ASSUMED)
  lyap_d0: 1.0e-8    # initial separation of the Lyapunov shadow trajectory (ASSUMED)
  lyap_renorm: 10    # renormalise the shadow every this many steps (ASSUMED)

classifier:          # regime thresholds (ASSUMED; definitions in src/vivnes/analysis/regimes.py)
  lyapunov_min: 0.01           # 1/tau: largest Lyapunov exponent above this -> chaotic
  locked_theta_range_max: 0.1  # rad: NES excursion below this -> locked
  rotation_min_revolutions: 1.0
  rotation_cv_max: 0.25        # std(theta')/|mean theta'| below this (with >= 1 turn) -> rotation
  smr_modulation_min: 0.2      # envelope modulation of the eta maxima above this -> SMR ...
  smr_min_revolutions: 1.0     # ... if theta's range covers this many turns

regimes:             # Figs 2-6: the paper's parameter sets; U is not given (ASSUMED, chosen
                     # inside the lock-in band where the classifier finds the named regime)
  scan_U: {start: 0.9, stop: 2.1, n: 241}   # m/s: grid on which the named regime is searched
  fig02: {regime: locked,   m_r: 0.1, r_r: 0.5,  zeta_theta: 0.2,  U: 1.30}
  fig03: {regime: periodic, m_r: 0.2, r_r: 0.1,  zeta_theta: 0.2,  U: 1.40}
  fig04: {regime: SMR,      m_r: 0.1, r_r: 0.05, zeta_theta: 0.05, U: 1.64}
  fig05: {regime: rotation, m_r: 0.5, r_r: 0.05, zeta_theta: 0.0,  U: 1.14}
  fig06: {regime: chaotic,  m_r: 0.1, r_r: 0.1,  zeta_theta: 0.0,  U: 1.50}

sweeps:              # Figs 7-8: bifurcation diagrams, one job per curve
  fig07:
    vary: r_r        # the paper's values are not given (ASSUMED set spanning the PSO bounds)
    values: [0.05, 0.1, 0.2, 0.3, 0.5]
    fixed: {m_r: 0.3, zeta_theta: 0.1}          # paper
    U: {start: 0.9, stop: 2.0, n: 441}          # m/s (ASSUMED: covers every curve's lock-in)
    start: fixed     # fixed (paper: every point from the same initial state) | up | down | both
                     # (continuation: each point from its neighbour's final state)
    classify: false  # also the regime and the Lyapunov exponent of every point (about doubles
                     # the cost; the regime maps classify a finer grid)
  fig08:
    vary: m_r
    values: [0.01, 0.05, 0.1, 0.2, 0.3]         # ASSUMED set spanning the PSO bounds
    fixed: {r_r: 0.05, zeta_theta: 0.1}         # paper
    U: {start: 0.9, stop: 2.0, n: 441}
    start: fixed
    classify: false

pso:                 # Sec. 4.3: particle-swarm optimisation of (m_r, r_r) with pyswarms' GlobalBestPSO
  zeta_theta: 0.1    # paper: "the damping ratio was fixed as zeta = 0.1" can only mean zeta_theta (docs/model.md §6.6)
  bounds: {m_r: [0.01, 0.3], r_r: [0.05, 0.5]}   # paper
  criteria: [total_energy, S, nes_share]          # paper's three cost functions
  # swarm settings: not given by the paper (ASSUMED); chosen so that all six runs take
  # about a minute on 2 cores and the swarm matches the dense grid's optimum
  n_particles: 30
  iterations: 40
  c1: 0.5
  c2: 0.3
  w: 0.9
  seed: 1
  bh_strategy: nearest   # clip at the bounds (the optima sit on r_r = 0.05)
  per_criterion: {}      # e.g. {S: {n_particles: 40}} overrides the settings above for one criterion
  flows:             # where a candidate is judged (ASSUMED, docs/model.md §6.7)
    band: {mode: band, Omega_lo: 0.85, Omega_hi: 1.3, n: 10}  # default reading: a band around resonance
    omega1: {mode: omega1}                                    # the literal reading: Omega = 1 only
  landscape: {n_m_r: 60, n_r_r: 60}                # dense grid that checks the swarm's optimum
  fig10_U: {start: 0.9, stop: 2.0, n: 441}         # m/s, U grid of Fig 10 (ASSUMED)
  fig10_start: fixed                               # as sweeps.figNN.start
  fig10_classify: false                            # as sweeps.figNN.classify

maps:                # beyond the paper: regime maps over (U, r_r) and (U, m_r) (ASSUMED grids)
  points_per_job: 4000   # grid points per Snakemake job (the shards a cluster would run)
  rr: {like: fig07, values: {start: 0.05, stop: 0.5, n: 40}, U: {start: 0.9, stop: 2.0, n: 200}}
  mr: {like: fig08, values: {start: 0.01, stop: 0.3, n: 40}, U: {start: 0.9, stop: 2.0, n: 200}}
                         # like: take m_r / r_r / zeta_theta from that sweep's `fixed`

hysteresis:          # up and down continuation sweeps of one PSO optimum and its baseline
  criterion: S           # the band optimum of this criterion
  U: {start: 0.9, stop: 2.0, n: 221}
  band_tol: 0.02         # |A_up - A_down| above this shades the hysteresis band

frequency:           # the lock-in frequency figure: f/f_n of eta and q against U (docs/model.md §13.1)
  baseline_of: S         # the locked baseline drawn: that of this criterion's band optimum
  U: {start: 0.9, stop: 2.0, n: 89}   # m/s; every band optimum and the baseline, recorded
  welch: {window: hann, nperseg: 4096}  # scipy.signal.welch over tau >= run.tau_permanent
                         # (ASSUMED: 4096 samples of dtau 0.1 resolve 1/410 cycles per unit tau,
                         # about 1.5 % of f_n, before the peak's parabolic refinement; a series
                         # shorter than nperseg is taken whole, one segment)

basins:              # basins of attraction over (theta(0), theta'(0)); eta(0) etc. as in `run`
  points_per_job: 1600
  theta0_n: 40           # theta(0) on [0, 2 pi), evenly; a multiple of 4 holds the paper's pi/2
  theta_dot0: {start: -2.0, stop: 2.0, n: 41}   # rad per unit tau; odd and symmetric: holds the paper's 0
  cases: [S_optimum, fig04]   # S_optimum: the band S optimum at Omega = 1; figNN: a regime example

review:              # the reviewer's view: claims report and integrator accuracy (ASSUMED)
  lockin_A_LO_min: 0.05      # a U is inside a curve's lock-in band if its baseline's A_LO >= this
  accuracy:
    points_per_curve: 4      # points of each Fig 7/8/10 curve, spread over its whole U grid, re-integrated
                             # three ways (so are the regime examples and every PSO optimum at each flow point)
    points_in_lockin: 8      # ... and this many more spread over the curve's lock-in band
                             # (its rows with A_LO >= lockin_A_LO_min; all of them if fewer)
    dt_fine: 0.025           # the finer RK4 step, below run.dt (here run.dt / 4)
    rtol: 1.0e-10            # DOP853 tolerances
    atol: 1.0e-12
    rel_tol: 0.01            # relative: |A - A_DOP853| / A_DOP853 above this, the point is cross-checked
    perturbed_starts: 4      # where RK4 and DOP853 disagree: this many perturbed starts by DOP853 ...
    perturbation: 1.0e-3     # ... each this far from the run's start (absolute, state units; docs/model.md)
    S_tol: 0.02              # an optimum's band S holds if |S_DOP853 - S_RK4| <= this
    confirm_points: 12       # a regime example's named regime is re-checked by the reference at
                             # the configured U and at this many scanned U where RK4 finds it
                             # (the nearest to the configured U)
  share_level: 90.0          # %: "NES share close to 100 %" means the peak share reaches this
  lyapunov:                  # the chaos indicator checked (results/lyapunov.md)
    cases: [fig06, fig03]    # regime examples checked (one chaotic, one periodic)
    check_window: null       # [a, b] tau window of the check; null: [run.tau_permanent, run.tau_end]
    rtol: 1.0e-10            # DOP853 tolerances of the tangent-linear estimate
    atol: 1.0e-12
    rel_tol: 0.2             # chaotic case: |DOP853 - kernel| / kernel allowed
    check_members: 10        # nearby starts of each chaotic example also checked by DOP853
    windows: null            # {start, stop, width} [tau]; null: 9 windows as long as the permanent
                             # regime, from tau_permanent (1000-2000, ..., 9000-10000)
    map_sample: 10           # chaotic points taken from each regime map (0: none)
    ensemble: 20             # nearby starts of each chaotic example: eta(0) (1 + k ensemble_rel),
    ensemble_rel: 1.0e-6     # k = 1..ensemble
    dop853_windows: false    # also DOP853 by window for the chaotic cases (slow: ~15 s)

plot:                # figure layout only: changing these reruns plots, never simulations
  width_in: 3.5      # inches (one journal column)
  regime_height_in: 4.2
  bifurcation_height_in: 3.2
  fontsize: 7.0
  marker_size: 0.8
  phase_height_in: 4.0   # the phase portraits and sections (results/fig_phase.pdf)
  no_viv_A: 0.005    # A/D = sqrt(2) std(eta) below this is drawn "no VIV" in the regime maps
                     # (ASSUMED; the figure only: the classifier's verdicts and tables keep theirs)

absorbers:           # beyond the paper: the absorbers compared at equal mass, `snakemake -j2 absorbers`
                     # (not part of `all`; docs/model.md §17). Each row's free parameters are optimised
                     # for band S (pso.flows.band, the swarm settings of pso: for S) at each m_r
  m_r: [0.02, 0.05, 0.1, 0.2, 0.3]
  bounds:            # the free parameters' bounds (ASSUMED, docs/model.md §17.2)
    rotational_nes: {r_r: [0.05, 0.5], zeta_theta: [0.0, 2.0]}   # r_r: the paper's bounds
    rotational_nes_paper: {r_r: [0.05, 0.5]}                     # zeta_theta = pso.zeta_theta
    tmd: {f: [0.5, 1.5], zeta_a: [0.0, 0.5]}
    cubic_nes: {log10_kappa: [-2.0, 6.0], zeta_a: [0.0, 0.5]}    # kappa from 0.01 to 1e6, in log10
  landscape_n: 25    # the landscape check: 25 points per free parameter (25 x 25; 25 for the paper's row)
  detune: [-0.2, -0.1, 0.1, 0.2]   # the structure's natural frequency off by this fraction, omega (1 + d)
  wide: {mode: band, Omega_lo: 0.5, Omega_hi: 2.0, n: 31}        # S_wide: beyond both lock-ins
  figure_m_r: 0.1    # the m_r of the figure's mistuning panel
  variants: [D_0.02, D_0.05]   # variants (of `variants:` below) whose absorber study's verdicts
                     # join the robustness table of `snakemake -j2 robustness` ([]: none; each
                     # costs about the main study again)

griffin:             # beyond the paper: the bare cylinder (no absorber) against the Griffin plot, in `all`
                     # (docs/model.md §20): results/fig_griffin.pdf, results/tables/griffin.csv, results/griffin.md
  m_star: [2.0, 5.0, 10.0, 20.0, 51.0, 200.0]   # m* = m / (rho pi D^2 / 4) (ASSUMED: water risers to chimneys)
  alpha: {start: 0.005, stop: 1.0, n: 8}        # mass-damping (m* + C_A) zeta, log-spaced; zeta follows
  C_A: 1.0           # the potential added-mass coefficient in alpha (Govardhan & Williamson 2006)
  water_below_m_star: 30.0   # m* below this: the cylinder sits in water, else in air (ASSUMED)
  fluids:            # density [kg/m^3] and kinematic viscosity [m^2/s] (Re = U D / nu of the fits)
    air: {rho: 1.225, nu: 1.5e-5}
    water: {rho: 1000.0, nu: 1.0e-6}
  wakes:             # wake constants besides the paper's (physics.lam, physics.A0), by name
    facchinetti_2004: {lam: 0.3, A0: 12.0}      # Facchinetti et al. (2004): epsilon = 0.3, A = 12
  U_r: {start: 2.5, stop: 16.0, n: 271}         # reduced velocity U / (f0 D) of every cylinder's sweep
  tau_end: 8000.0    # ASSUMED: the paper's 2000 leaves m* = 200 at 74 % of its settled peak (docs/model.md §20)
  tau_permanent: 7000.0
  lockin_fraction: 0.5   # the lock-in band: U_r around the peak where A >= this x the peak (ASSUMED)
  factor: 1.5        # verdict rule, fixed before any run: model within this factor of a fit

cylinders:           # issue 35 item 2, the design chart (`snakemake -j2 cylinders`, not in `all`; docs/model.md
                     # §20.7): the absorber study on each cylinder, judged over that cylinder's own lock-in
                     # (griffin.lockin_fraction of its bare peak); fluid, rho, C_A as griffin:
  m_star: [2.0, 5.0, 10.0, 20.0, paper, 200.0]   # paper: physics' m and rho, m* = 50.8; at zeta =
                     # physics.zeta the paper's cylinder, where the chart also optimises for the
                     # paper's band as the absorber study does (rows objective = band), held to its rows
  zeta: [0.0013, 0.005, 0.02]
  m_r: [0.02, 0.05, 0.1]   # the added-mass budgets
  U_r: {start: 2.5, stop: 16.0, n: 136}   # the bare cylinder's sweep that sets each band
  band_n: 6          # Omega points over the cell's lock-in band (ASSUMED, sized small)
  swarm: {n_particles: 25, iterations: 25}   # over pso: (criterion S), ASSUMED: sized so that `cylinders` takes about 15 min on 2 cores (docs/model.md §20.7)
  landscape_n: 5     # the landscape check per free parameter (as absorbers.landscape_n)
  detune: [-0.1, 0.1]   # the winner's mistuning check
  seeds: [1, 2, 3]   # swarm seeds of every optimisation: the best kept, S_seed_spread = max - min of their best S
  stroke_limit_D: 1.0   # D, the stroke limit of the second winner (rows of stroke_over_D <= it; ASSUMED)
  pareto_m_r: 0.05   # the budget (one of m_r) of fig_design_pareto, residual against stroke on the paper's cylinder
  variants: []       # variants (of `variants:` below) whose design chart's verdicts join the robustness
                     # table of `snakemake -j2 robustness` ([]: none; each runs the whole chart again)

paper:               # the reproduction article, `snakemake -j2 paper` -> results/paper/article.pdf
                     # (not part of `all`; needs TeX Live, README "Set up")
  robustness: false  # true: the article includes the robustness table (`snakemake -j2 robustness`
                     # runs every variant first, about 22 minutes on 2 cores)
  design_chart: false  # true: the article includes the design chart (`snakemake -j2 cylinders`,
                     # one optimisation job per cylinder, builds it first; never per variant)

variants:            # named deep overrides of this file, each built into results/variants/<name>/
                     # by `snakemake -j2 robustness` (not part of `all`) and checked like it.
                     # Grids in reduced velocity U_r = U / (f0 D) (f0 = omega0 / 2 pi, about
                     # 10 Hz) cover the same part of lock-in whatever D; the main grids above
                     # (0.9-2.1 m/s at D = 0.03 m) are about U_r 3.0-7.0; the D variants give
                     # the regime examples in U_r too (the main U / 0.29985 m/s, to 4 figures),
                     # so each sits at the same Omega as in the main run, inside its lock-in.
  D_0.02:
    physics: {D: 0.02}
    review: &variant_review {lyapunov: {map_sample: 0}}  # the claims need no regime maps
    regimes: &regimes_U_r
      scan_U: &scan_U_r {start: 3.0, stop: 7.0, n: 241, unit: U_r}
      fig02: {U_r: 4.336}
      fig03: {U_r: 4.669}
      fig04: {U_r: 5.469}
      fig05: {U_r: 3.802}
      fig06: {U_r: 5.003}
    sweeps: &sweeps_U_r
      fig07: {U: {start: 3.0, stop: 6.7, n: 441, unit: U_r}}
      fig08: {U: {start: 3.0, stop: 6.7, n: 441, unit: U_r}}
  D_0.05:
    physics: {D: 0.05}
    review: *variant_review
    regimes: *regimes_U_r
    sweeps: *sweeps_U_r
  dt_0.025:          # RK4 at a quarter of the paper's step
    run: {dt: 0.025}
    review: {lyapunov: {map_sample: 0}, accuracy: {dt_fine: 0.00625}}  # the finer step a quarter of it too
  long:              # is the paper's "permanent regime" permanent? judged on tau 9000-10000
    run: {tau_end: 10000.0, tau_permanent: 9000.0}
    review: *variant_review
