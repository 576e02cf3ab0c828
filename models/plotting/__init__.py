"""The figures of one case and its animation (matplotlib, Agg); each study room draws its own figures in its
``plots`` module.

=================== ============================================================
module              holds
=================== ============================================================
case_plots          the figures of one case
animation           a saved run drawn frame by frame: geometry, force arrows, GIF/MP4 and stills
=================== ============================================================
"""
