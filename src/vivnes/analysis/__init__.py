"""What results say, without running an integrator: the regime classifier, the suppression
S (paper Eq. 3), the claims with their computed verdicts, the robustness table, the survival of
the optima under a second integrator, the Lyapunov review's arithmetic, the absorber study's
verdicts and Poincaré sections.  Table arithmetic on numpy and pandas: no numba, no scipy, so
table and Markdown jobs (and the workflow's own process) start light."""
