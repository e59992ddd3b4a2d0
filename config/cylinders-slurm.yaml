# A larger design chart for a cluster (docs/model.md §20.7, "Cost and scale"): layered over the
# main config, it replaces only the `cylinders:` grid and swarm,
#   snakemake --profile profiles/slurm cylinders --configfile config/config.yaml config/cylinders-slurm.yaml
# 13 m* x 6 zeta = 78 cylinders (one design_cell job each), 5 added-mass budgets, a 30 x 30 swarm
# (the absorber study's size for its landscape-checked rows is 30 x 40), 10 band points, a finer
# U_r sweep.  Each job asks for the runtime its size needs (vivnes.config.limits.design_cell_minutes);
# its results replace the default chart's under results/ (same file names).
cylinders:
  m_star: [1.5, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, paper, 100.0, 200.0, 500.0]
  zeta: [0.0013, 0.003, 0.005, 0.01, 0.02, 0.05]
  m_r: [0.01, 0.02, 0.05, 0.1, 0.2]
  U_r: {start: 2.0, stop: 18.0, n: 321}
  band_n: 10
  swarm: {n_particles: 30, iterations: 30}
  landscape_n: 9
  detune: [-0.1, -0.05, 0.05, 0.1]
