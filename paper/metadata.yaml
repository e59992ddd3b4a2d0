# The reproduction article's metadata, in the ReScience C form (a replication): the
# original article, the code, the data, the authors.  `snakemake -j2 paper` reads it; the
# title's mark ([Re] or [¬Re]) is not written here: the claims' totals decide it
# (vivnes.present.article.MARK_RULE), so the title below carries none.
title: "Passive Control of Vortex-Induced Vibrations with a Rotational Nonlinear Energy Sink"
authors:
  - name: The vivnes developers
    affiliations: 1,*
affiliations:
  - code: 1
    name: vivnes project
    address: ""
keywords: vortex-induced vibration, nonlinear energy sink, wake oscillator, particle swarm optimisation, Python, Snakemake
code:
  url: ""     # the repository's address, once published
  doi: ""
  swh: ""
data:
  url: ""     # the results archive (snakemake -j2 archive), once deposited (.zenodo.json)
  doi: ""
replication:
  cite: >-
    G. Placeres Araujo, J. A. I. da Silva, F. D. Marques, Passive Control of
    Vortex-Induced Vibrations with a Rotational Nonlinear Energy Sink, Department of
    Mechanical Engineering, São Carlos School of Engineering, University of São Paulo
  bib: placeres
  url: ""
  doi: ""
bibliography: references.bib
type: Replication
domain: Nonlinear dynamics, fluid-structure interaction
language: Python
# to be filled at acceptance
review:
  url: ""
contributors: []
dates:
  received: ""
  accepted: ""
  published: ""
article:
  number: ""
  doi: ""
  url: ""
journal:
  name: ReScience C
  issn: ""
  volume: ""
  issue: ""
