"""The paper's parameter studies.

============ ============================================================
module       holds
============ ============================================================
study        speed and load sweeps, L16, V against arc: case specs, rows, CSVs, the resumable runner
orthogonal   the L16(4^2) orthogonal design and its range analysis
plots        the figures of the studies, drawn from their CSVs only
============ ============================================================
"""
