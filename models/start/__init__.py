"""The quasi-static state a run starts from (no dynamics; the torque-balanced start, which runs the
ODE twin, is in ``models.run``).

=============== ============================================================
module          holds
=============== ============================================================
initial_state   the quasi-static state: rollers seated, the inner ring at its load equilibrium
root_finding    Brent's bracketing root finder used by the quasi-static state
=============== ============================================================
"""
