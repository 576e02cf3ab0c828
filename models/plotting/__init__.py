"""The figures of one case (matplotlib, Agg); each study room draws its own figures in its ``plots`` module.

=================== ============================================================
module              holds
=================== ============================================================
case_plots          the figures of one case
=================== ============================================================
"""
