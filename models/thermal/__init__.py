"""The thermal network and its coupling to the dynamics.

=========== ============================================================
module      holds
=========== ============================================================
network     the lumped thermal network of bearing, shaft, housing and oil supply
coupling    viscosity from temperature, iterated with the dynamics to a fixed point
study       temperatures over speed, load and oil flow
band_files  the committed thermal bands' file names and how the pages show them
plots       the thermal network's figures and tables
=========== ============================================================
"""
