"""How results are shown: figure style and names, every figure, the Markdown reports and
their HTML pages, and the regime figure of one design run outside the workflow.  Light (no
numba, no scipy): a plot or report job starts without the kernels."""
