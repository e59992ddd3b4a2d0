# The tiny configuration: the main config/config.yaml with every grid, swarm and time span
# cut down so that the whole workflow builds in a few minutes on 2 cores.  The tests build it
# (tests/wfhelp.py), and so can anyone:
#   snakemake -j2 all --directory .test      (from the repository's root)
# It is a smoke test of the pipeline, not a result: tau_end 60 leaves no permanent regime.
physics:
  m: 0.044
  omega0: 62.8
  zeta: 0.0013
  rho: 1.225
  D: 0.03
  C_D: 1.2
  C_L0: 0.3
  St: 0.2
  lam: 0.24
  A0: 15.0
run:
  tau_end: 60.0
  dt: 0.1
  tau_permanent: 30.0
  initial:
    eta0: 0.01
    eta_dot0: 0.0
    theta0: 1.5707963267948966
    theta_dot0: 0.0
    q0: 0.0
    q_dot0: 0.0
  max_peaks: 512
  blowup_bound: 1000000.0
  lyap_d0: 1.0e-08
  lyap_renorm: 10
classifier:
  lyapunov_min: 0.01
  locked_theta_range_max: 0.1
  rotation_min_revolutions: 1.0
  rotation_cv_max: 0.25
  smr_modulation_min: 0.2
  smr_min_revolutions: 1.0
regimes:
  scan_U:
    start: 1.2
    stop: 1.6
    n: 4
  fig02:
    regime: locked
    m_r: 0.1
    r_r: 0.5
    zeta_theta: 0.2
    U: 1.3
  fig03:
    regime: periodic
    m_r: 0.2
    r_r: 0.1
    zeta_theta: 0.2
    U: 1.4
  fig04:
    regime: SMR
    m_r: 0.1
    r_r: 0.05
    zeta_theta: 0.05
    U: 1.64
  fig05:
    regime: rotation
    m_r: 0.5
    r_r: 0.05
    zeta_theta: 0.0
    U: 1.14
  fig06:
    regime: chaotic
    m_r: 0.1
    r_r: 0.1
    zeta_theta: 0.0
    U: 1.5
sweeps:
  fig07:
    vary: r_r
    values:
    - 0.05
    - 0.1
    fixed:
      m_r: 0.3
      zeta_theta: 0.1
    U:
      start: 1.2
      stop: 1.6
      n: 6
    start: fixed
    classify: false
  fig08:
    vary: m_r
    values:
    - 0.01
    - 0.05
    fixed:
      r_r: 0.05
      zeta_theta: 0.1
    U:
      start: 1.2
      stop: 1.6
      n: 6
    start: fixed
    classify: false
pso:
  zeta_theta: 0.1
  bounds:
    m_r:
    - 0.01
    - 0.3
    r_r:
    - 0.05
    - 0.5
  criteria:
  - total_energy
  - S
  - nes_share
  n_particles: 4
  iterations: 3
  c1: 0.5
  c2: 0.3
  w: 0.9
  seed: 1
  bh_strategy: nearest
  per_criterion: {}
  flows:
    band:
      mode: band
      Omega_lo: 0.85
      Omega_hi: 1.3
      n: 3
    omega1:
      mode: omega1
  landscape:
    n_m_r: 3
    n_r_r: 3
  fig10_U:
    start: 1.2
    stop: 1.6
    n: 4
  fig10_start: fixed
  fig10_classify: false
maps:
  points_per_job: 5
  rr:
    like: fig07
    values:
      start: 0.05
      stop: 0.5
      n: 3
    U:
      start: 1.2
      stop: 1.6
      n: 4
  mr:
    like: fig08
    values:
      start: 0.01
      stop: 0.3
      n: 3
    U:
      start: 1.2
      stop: 1.6
      n: 4
hysteresis:
  criterion: S
  U:
    start: 1.2
    stop: 1.6
    n: 4
  band_tol: 0.02
frequency:
  baseline_of: S
  U:
    start: 1.2
    stop: 1.6
    n: 4
  welch:
    window: hann
    nperseg: 128
basins:
  points_per_job: 4
  theta0_n: 4
  theta_dot0:
    start: -1.0
    stop: 1.0
    n: 3
  cases:
  - S_optimum
  - fig04
review:
  lockin_A_LO_min: 0.05
  accuracy:
    points_per_curve: 4
    points_in_lockin: 8
    dt_fine: 0.025
    rtol: 1.0e-10
    atol: 1.0e-12
    rel_tol: 0.01
    perturbed_starts: 4
    perturbation: 0.001
    S_tol: 0.02
    confirm_points: 12
  share_level: 90.0
  lyapunov:
    cases:
    - fig06
    - fig03
    check_window: null
    rtol: 1.0e-10
    atol: 1.0e-12
    rel_tol: 0.2
    check_members: 10
    windows: null
    map_sample: 10
    ensemble: 20
    ensemble_rel: 1.0e-06
    dop853_windows: false
plot:
  width_in: 3.5
  regime_height_in: 4.2
  bifurcation_height_in: 3.2
  fontsize: 7.0
  marker_size: 0.8
  phase_height_in: 4.0
  no_viv_A: 0.005
absorbers:
  m_r:
  - 0.05
  - 0.2
  bounds:
    rotational_nes:
      r_r:
      - 0.05
      - 0.5
      zeta_theta:
      - 0.0
      - 2.0
    rotational_nes_paper:
      r_r:
      - 0.05
      - 0.5
    tmd:
      f:
      - 0.5
      - 1.5
      zeta_a:
      - 0.0
      - 0.5
    cubic_nes:
      log10_kappa:
      - -2.0
      - 6.0
      zeta_a:
      - 0.0
      - 0.5
  landscape_n: 3
  detune:
  - -0.1
  - 0.2
  wide:
    mode: band
    Omega_lo: 0.6
    Omega_hi: 1.6
    n: 5
  figure_m_r: 0.2
  variants: []
griffin:
  m_star:
  - 5.0
  - 200.0
  alpha:
    start: 0.01
    stop: 0.5
    n: 2
  C_A: 1.0
  water_below_m_star: 30.0
  fluids:
    air:
      rho: 1.225
      nu: 1.5e-05
    water:
      rho: 1000.0
      nu: 1.0e-06
  wakes:
    facchinetti_2004:
      lam: 0.3
      A0: 12.0
  U_r:
    start: 3.0
    stop: 9.0
    n: 13
  tau_end: 60.0
  tau_permanent: 30.0
  lockin_fraction: 0.5
  factor: 1.5
cylinders:
  m_star:
  - 5.0
  - paper
  zeta:
  - 0.0013
  m_r:
  - 0.05
  U_r:
    start: 3.0
    stop: 9.0
    n: 7
  band_n: 2
  swarm:
    n_particles: 2
    iterations: 1
  landscape_n: 2
  detune:
  - -0.1
  seeds:
  - 1
  - 2
  stroke_limit_D: 1.0
  pareto_m_r: 0.05
  variants: []
paper:
  robustness: false
  design_chart: false
