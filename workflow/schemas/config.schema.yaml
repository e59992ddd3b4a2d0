$schema: "https://json-schema.org/draft/2020-12/schema"
description: vivnes config/config.yaml (checked before any job runs)
type: object
additionalProperties: false
required: [physics, run, classifier, regimes, sweeps, pso, maps, hysteresis, frequency, basins, review, plot, absorbers, griffin, cylinders]
$defs:
  pos: {type: number, exclusiveMinimum: 0}
  fluid:  # density [kg/m^3] and kinematic viscosity [m^2/s]
    type: object
    additionalProperties: false
    required: [rho, nu]
    properties:
      rho: {type: number, exclusiveMinimum: 0}
      nu: {type: number, exclusiveMinimum: 0}
  nonneg: {type: number, minimum: 0}
  grid:
    type: object
    additionalProperties: false
    required: [start, stop, n]
    properties:
      start: {$ref: "#/$defs/pos"}
      stop: {$ref: "#/$defs/pos"}
      n: {type: integer, minimum: 2}
  flow_grid:  # flow speeds: m/s (default) or reduced velocity U_r = U / (f0 D), f0 = omega0 / (2 pi)
    type: object
    additionalProperties: false
    required: [start, stop, n]
    properties:
      start: {$ref: "#/$defs/pos"}
      stop: {$ref: "#/$defs/pos"}
      n: {type: integer, minimum: 2}
      unit: {enum: [m/s, U_r]}
  signed_grid:
    type: object
    additionalProperties: false
    required: [start, stop, n]
    properties:
      start: {type: number}
      stop: {type: number}
      n: {type: integer, minimum: 1}
  bound_pair_nonneg:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number, minimum: 0}
  bound_pair_pos:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number, exclusiveMinimum: 0}
  flow:
    type: object
    additionalProperties: false
    required: [mode]
    properties:
      mode: {enum: [band, omega1, fixed_U]}
      Omega_lo: {$ref: "#/$defs/pos"}
      Omega_hi: {$ref: "#/$defs/pos"}
      n: {type: integer, minimum: 2}
      U: {type: array, minItems: 1, items: {$ref: "#/$defs/pos"}}
  regime_case:
    type: object
    additionalProperties: false
    required: [regime, m_r, r_r, zeta_theta]  # and one of U, U_r (vivnes.config.checks.regime_speed_problems)
    properties:
      regime: {enum: [locked, periodic, SMR, rotation, chaotic]}
      m_r: {$ref: "#/$defs/nonneg"}
      r_r: {$ref: "#/$defs/pos"}
      zeta_theta: {$ref: "#/$defs/nonneg"}
      U: {$ref: "#/$defs/pos"}    # m/s
      U_r: {$ref: "#/$defs/pos"}  # reduced velocity U / (f0 D), converted with this config's D
  sweep:
    type: object
    additionalProperties: false
    required: [vary, values, fixed, U, start, classify]
    properties:
      vary: {enum: [r_r, m_r, zeta_theta]}
      values: {type: array, minItems: 1, items: {$ref: "#/$defs/nonneg"}}
      fixed:
        type: object
        additionalProperties: false
        properties:
          m_r: {$ref: "#/$defs/nonneg"}
          r_r: {$ref: "#/$defs/pos"}
          zeta_theta: {$ref: "#/$defs/nonneg"}
      U: {$ref: "#/$defs/flow_grid"}
      start: {$ref: "#/$defs/start"}
      classify: {type: boolean}
  start: {enum: [fixed, up, down, both]}
  map:
    type: object
    additionalProperties: false
    required: [like, values, U]
    properties:
      like: {enum: [fig07, fig08]}
      values: {$ref: "#/$defs/grid"}
      U: {$ref: "#/$defs/flow_grid"}
properties:
  variants:  # named deep overrides of this configuration, each checked like it (see README)
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$", maxLength: 64}
    additionalProperties: {type: object}
  physics:
    type: object
    additionalProperties: false
    required: [m, omega0, zeta, rho, D, C_D, C_L0, St, lam, A0]
    properties:
      m: {$ref: "#/$defs/pos"}
      omega0: {$ref: "#/$defs/pos"}
      zeta: {$ref: "#/$defs/nonneg"}
      rho: {$ref: "#/$defs/nonneg"}
      D: {$ref: "#/$defs/pos"}
      C_D: {$ref: "#/$defs/nonneg"}
      C_L0: {$ref: "#/$defs/nonneg"}
      St: {$ref: "#/$defs/pos"}
      lam: {$ref: "#/$defs/nonneg"}
      A0: {type: number}
  run:
    type: object
    additionalProperties: false
    required: [tau_end, dt, tau_permanent, initial, max_peaks, blowup_bound, lyap_d0, lyap_renorm]
    properties:
      tau_end: {$ref: "#/$defs/pos"}
      dt: {$ref: "#/$defs/pos"}
      tau_permanent: {$ref: "#/$defs/nonneg"}
      initial:
        type: object
        additionalProperties: false
        required: [eta0, eta_dot0, theta0, theta_dot0, q0, q_dot0]
        properties:
          eta0: {type: number}
          eta_dot0: {type: number}
          theta0: {type: number}
          theta_dot0: {type: number}
          q0: {type: number}
          q_dot0: {type: number}
      max_peaks: {type: integer, minimum: 1}
      blowup_bound: {$ref: "#/$defs/pos"}
      lyap_d0: {$ref: "#/$defs/pos"}
      lyap_renorm: {type: integer, minimum: 1}
      dt_override: {type: boolean}  # optional (default false): run a dt past the RK4 bound (docs/model.md §7.5)
  classifier:  # bounds: a threshold outside them switches a regime off or labels everything with it
    type: object
    additionalProperties: false
    required: [lyapunov_min, locked_theta_range_max, rotation_min_revolutions, rotation_cv_max,
               smr_modulation_min, smr_min_revolutions]
    properties:
      lyapunov_min: {type: number, exclusiveMinimum: 0, maximum: 1}        # 1/tau
      locked_theta_range_max: {type: number, exclusiveMinimum: 0, maximum: 6.283185307179586}  # rad, < one turn
      rotation_min_revolutions: {type: number, exclusiveMinimum: 0, maximum: 1000}
      rotation_cv_max: {type: number, exclusiveMinimum: 0, maximum: 1}
      smr_modulation_min: {type: number, exclusiveMinimum: 0, maximum: 1}  # the modulation is in [0, 1]
      smr_min_revolutions: {type: number, exclusiveMinimum: 0, maximum: 1000}
  regimes:
    type: object
    additionalProperties: false
    required: [scan_U, fig02, fig03, fig04, fig05, fig06]
    properties:
      scan_U: {$ref: "#/$defs/flow_grid"}
      fig02: {$ref: "#/$defs/regime_case"}
      fig03: {$ref: "#/$defs/regime_case"}
      fig04: {$ref: "#/$defs/regime_case"}
      fig05: {$ref: "#/$defs/regime_case"}
      fig06: {$ref: "#/$defs/regime_case"}
  sweeps:
    type: object
    additionalProperties: false
    required: [fig07, fig08]
    properties:
      fig07: {$ref: "#/$defs/sweep"}
      fig08: {$ref: "#/$defs/sweep"}
  pso:
    type: object
    additionalProperties: false
    required: [zeta_theta, bounds, criteria, n_particles, iterations, c1, c2, w, seed, bh_strategy,
               per_criterion, flows, landscape, fig10_U, fig10_start, fig10_classify]
    properties:
      zeta_theta: {$ref: "#/$defs/nonneg"}
      bounds:
        type: object
        additionalProperties: false
        required: [m_r, r_r]
        properties:
          m_r: {$ref: "#/$defs/bound_pair_nonneg"}
          r_r: {$ref: "#/$defs/bound_pair_pos"}
      criteria:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [total_energy, S, nes_share]}
      n_particles: {type: integer, minimum: 1}
      iterations: {type: integer, minimum: 1}
      c1: {$ref: "#/$defs/nonneg"}
      c2: {$ref: "#/$defs/nonneg"}
      w: {$ref: "#/$defs/nonneg"}
      seed: {type: integer, minimum: 0}
      bh_strategy: {enum: [nearest, periodic, reflective, random, shrink, intermediate]}
      per_criterion:
        type: object
        additionalProperties: false
        patternProperties:
          "^(total_energy|S|nes_share)$":
            type: object
            additionalProperties: false
            properties:
              n_particles: {type: integer, minimum: 1}
              iterations: {type: integer, minimum: 1}
              c1: {$ref: "#/$defs/nonneg"}
              c2: {$ref: "#/$defs/nonneg"}
              w: {$ref: "#/$defs/nonneg"}
              seed: {type: integer, minimum: 0}
      flows:
        type: object
        additionalProperties: false
        required: [band, omega1]
        patternProperties:
          "^[A-Za-z0-9_][A-Za-z0-9_.-]*$": {$ref: "#/$defs/flow"}  # a safe file name
      landscape:
        type: object
        additionalProperties: false
        required: [n_m_r, n_r_r]
        properties:
          n_m_r: {type: integer, minimum: 2}
          n_r_r: {type: integer, minimum: 2}
      fig10_U: {$ref: "#/$defs/flow_grid"}
      fig10_start: {$ref: "#/$defs/start"}
      fig10_classify: {type: boolean}
  maps:
    type: object
    additionalProperties: false
    required: [points_per_job, rr, mr]
    properties:
      points_per_job: {type: integer, minimum: 1}
      rr: {$ref: "#/$defs/map"}
      mr: {$ref: "#/$defs/map"}
  hysteresis:
    type: object
    additionalProperties: false
    required: [criterion, U, band_tol]
    properties:
      criterion: {enum: [total_energy, S, nes_share]}
      U: {$ref: "#/$defs/flow_grid"}
      band_tol: {$ref: "#/$defs/pos"}
  frequency:
    type: object
    additionalProperties: false
    required: [baseline_of, U, welch]
    properties:
      baseline_of: {enum: [total_energy, S, nes_share]}
      U: {$ref: "#/$defs/flow_grid"}
      welch:
        type: object
        additionalProperties: false
        required: [window, nperseg]
        properties:
          window: {enum: [hann, hamming, blackman]}
          nperseg: {type: integer, minimum: 16}
  basins:
    type: object
    additionalProperties: false
    required: [points_per_job, theta0_n, theta_dot0, cases]
    properties:
      points_per_job: {type: integer, minimum: 1}
      theta0_n: {type: integer, minimum: 1}
      theta_dot0: {$ref: "#/$defs/signed_grid"}
      cases:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^(S_optimum|total_energy_optimum|nes_share_optimum|fig0[2-6])$"}
  review:
    type: object
    additionalProperties: false
    required: [lockin_A_LO_min, accuracy, share_level, lyapunov]
    properties:
      lockin_A_LO_min: {$ref: "#/$defs/pos"}
      accuracy:
        type: object
        additionalProperties: false
        required: [points_per_curve, points_in_lockin, dt_fine, rtol, atol, rel_tol, S_tol, confirm_points,
                   perturbed_starts, perturbation]
        properties:
          points_per_curve: {type: integer, minimum: 0}
          points_in_lockin: {type: integer, minimum: 0}
          confirm_points: {type: integer, minimum: 0}
          dt_fine: {$ref: "#/$defs/pos"}
          rtol: {$ref: "#/$defs/pos"}
          atol: {$ref: "#/$defs/pos"}
          rel_tol: {$ref: "#/$defs/pos"}
          S_tol: {$ref: "#/$defs/pos"}
          perturbed_starts: {type: integer, minimum: 0, maximum: 64}
          perturbation: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      share_level: {type: number, exclusiveMinimum: 0, maximum: 100}
      lyapunov:
        type: object
        additionalProperties: false
        required: [cases, check_window, rtol, atol, rel_tol, check_members, windows, map_sample,
                   ensemble, ensemble_rel, dop853_windows]
        properties:
          cases: {type: array, minItems: 1, items: {enum: [fig02, fig03, fig04, fig05, fig06]}}
          check_window:
            oneOf:
              - {type: "null"}
              - {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/nonneg"}}
          rtol: {$ref: "#/$defs/pos"}
          atol: {$ref: "#/$defs/pos"}
          rel_tol: {$ref: "#/$defs/pos"}
          check_members: {type: integer, minimum: 0}
          windows:
            oneOf:
              - {type: "null"}
              - type: object
                additionalProperties: false
                required: [start, stop, width]
                properties:
                  start: {$ref: "#/$defs/nonneg"}
                  stop: {$ref: "#/$defs/pos"}
                  width: {$ref: "#/$defs/pos"}
          map_sample: {type: integer, minimum: 0}
          ensemble: {type: integer, minimum: 0}
          ensemble_rel: {$ref: "#/$defs/pos"}
          dop853_windows: {type: boolean}
  limits:  # optional: refuse a config whose jobs would exceed these (defaults in vivnes.config.limits.LIMITS)
    type: object
    additionalProperties: false
    properties:
      job_memory_gib: {$ref: "#/$defs/pos"}   # estimated memory of one job (default 4)
      jobs: {type: integer, minimum: 1}       # jobs of `snakemake all` (default 10000)
      points: {type: integer, minimum: 1}     # points of one sharded grid (default 10000000)
      max_hours: {$ref: "#/$defs/pos"}        # estimated CPU hours of `all` from scratch (default 48)
      step_rate: {$ref: "#/$defs/pos"}        # RK4 design-point steps per CPU second, for that estimate (default 5.5e6)
  plot:
    type: object
    additionalProperties: false
    required: [width_in, regime_height_in, bifurcation_height_in, fontsize, marker_size, phase_height_in,
               no_viv_A]
    properties:
      width_in: {$ref: "#/$defs/pos"}
      regime_height_in: {$ref: "#/$defs/pos"}
      bifurcation_height_in: {$ref: "#/$defs/pos"}
      fontsize: {$ref: "#/$defs/pos"}
      marker_size: {$ref: "#/$defs/pos"}
      phase_height_in: {$ref: "#/$defs/pos"}
      no_viv_A: {type: number, minimum: 0, maximum: 0.5}  # A/D [-]; 0: no point is masked
  absorbers:  # the absorber comparison, `snakemake -j2 absorbers` (docs/model.md §17)
    type: object
    additionalProperties: false
    required: [m_r, bounds, landscape_n, detune, wide, figure_m_r]
    properties:
      m_r:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      variants:  # names of `variants:` whose absorber verdicts join the robustness table
        type: array
        uniqueItems: true
        items: {type: string}
      bounds:  # each absorber's free fields; log10_kappa: kappa searched in log10
        type: object
        additionalProperties: false
        required: [rotational_nes, rotational_nes_paper, tmd, cubic_nes]
        properties:
          rotational_nes:
            type: object
            additionalProperties: false
            required: [r_r, zeta_theta]
            properties:
              r_r: {$ref: "#/$defs/bound_pair_pos"}
              zeta_theta: {$ref: "#/$defs/bound_pair_nonneg"}
          rotational_nes_paper:
            type: object
            additionalProperties: false
            required: [r_r]
            properties:
              r_r: {$ref: "#/$defs/bound_pair_pos"}
          tmd:
            type: object
            additionalProperties: false
            required: [f, zeta_a]
            properties:
              f: {$ref: "#/$defs/bound_pair_pos"}
              zeta_a: {$ref: "#/$defs/bound_pair_nonneg"}
          cubic_nes:
            type: object
            additionalProperties: false
            required: [log10_kappa, zeta_a]
            properties:
              log10_kappa:
                type: array
                minItems: 2
                maxItems: 2
                items: {type: number, minimum: -12, maximum: 12}
              zeta_a: {$ref: "#/$defs/bound_pair_nonneg"}
      landscape_n: {type: integer, minimum: 2}
      detune:  # the structure's natural frequency off by this fraction: omega (1 + d)
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: -1, maximum: 1}
      wide:
        type: object
        additionalProperties: false
        required: [mode, Omega_lo, Omega_hi, n]
        properties:
          mode: {enum: [band]}
          Omega_lo: {$ref: "#/$defs/pos"}
          Omega_hi: {$ref: "#/$defs/pos"}
          n: {type: integer, minimum: 2}
      figure_m_r: {$ref: "#/$defs/pos"}
  griffin:  # the bare cylinder against the Griffin plot (docs/model.md §20), in `all`
    type: object
    additionalProperties: false
    required: [m_star, alpha, C_A, water_below_m_star, fluids, wakes, U_r, tau_end, tau_permanent,
               lockin_fraction, factor]
    properties:
      m_star:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0.54}  # above Govardhan & Williamson's critical mass
      alpha: {$ref: "#/$defs/grid"}
      C_A: {$ref: "#/$defs/nonneg"}
      water_below_m_star: {$ref: "#/$defs/nonneg"}
      fluids:
        type: object
        additionalProperties: false
        required: [air, water]
        properties:
          air: {$ref: "#/$defs/fluid"}
          water: {$ref: "#/$defs/fluid"}
      wakes:
        type: object
        propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$", not: {const: paper}}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [lam, A0]
          properties:
            lam: {$ref: "#/$defs/pos"}
            A0: {type: number}
      U_r: {$ref: "#/$defs/grid"}
      tau_end: {$ref: "#/$defs/pos"}
      tau_permanent: {$ref: "#/$defs/nonneg"}
      lockin_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      factor: {type: number, exclusiveMinimum: 1}
  cylinders:  # the design chart, `snakemake -j2 cylinders` (docs/model.md §20.7)
    type: object
    additionalProperties: false
    required: [m_star, zeta, m_r, U_r, band_n, swarm, landscape_n, detune, seeds, stroke_limit_D, pareto_m_r]
    properties:
      m_star:  # numbers, or `paper`: physics' own m and rho (m* = m / (rho pi D^2 / 4))
        type: array
        minItems: 1
        uniqueItems: true
        items:
          anyOf:
            - {type: number, exclusiveMinimum: 0.54}
            - {const: paper}
      zeta:  # above 0: the chart places each cell at alpha = (m* + C_A) zeta on a log axis
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      m_r:  # as absorbers.m_r
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      U_r: {$ref: "#/$defs/grid"}
      band_n: {type: integer, minimum: 2}
      swarm:
        type: object
        additionalProperties: false
        properties:
          n_particles: {type: integer, minimum: 1}
          iterations: {type: integer, minimum: 1}
      landscape_n: {type: integer, minimum: 2}
      detune:
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: -1, maximum: 1}
      seeds:  # swarm seeds of every optimisation (the best kept; S_seed_spread their max - min)
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      stroke_limit_D: {$ref: "#/$defs/pos"}  # D, the stroke limit of the second winner
      pareto_m_r: {type: number, exclusiveMinimum: 0}  # one of m_r: the budget of fig_design_pareto
      variants:  # names of `variants:` whose design chart's verdicts join the robustness table
        type: array
        uniqueItems: true
        items: {type: string}
  paper:  # the reproduction article, `snakemake -j2 paper` (not part of `all`; needs TeX)
    type: object
    additionalProperties: false
    default: {robustness: false, design_chart: false}
    properties:
      robustness: {type: boolean, default: false}  # include the robustness table (runs the variants)
      design_chart: {type: boolean, default: false}  # include the design chart (runs `cylinders`)
