"""Input: the parameter set and everything read off it before a run.

=================== ============================================================
module              holds
=================== ============================================================
parameters          the typed, immutable parameter set (SI), its physical admissibility checks, TOML files
defaults            run defaults and the paper's operating points, defined once
derived             quantities derived from the parameters: geometry, masses, stiffnesses, viscosity, films
checks              the ranges a run has been shown to work in, the run options, the result guard
kernel_parameters   the compiled kernels' parameter vector, packed from the parameter set
admissibility       the admissible range of every parameter, the relations between them, the likely cause of a failure
=================== ============================================================
"""
