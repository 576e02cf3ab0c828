"""The model: input, engines, start, analysis, runs, studies, uncertainty, thermal network, output, figures.

Each room is a subpackage; a room imports only from the rooms above it in this table (and from
``vpocket_crb.contact_callbacks``, the contact laws and kernels below them all).

===============  ==============================================================================
room             holds
===============  ==============================================================================
``errors``       the error hierarchy of the package (a module, not a room)
``params``       the parameter set, run defaults, derived quantities, admissibility and range checks
``output``       atomic files, output folders with a manifest, locks, strict JSON
``engines``      the Exudyn model, the hand-written ODE twin, the joint variant, sensors, recording
``start``        the quasi-static and the torque-balanced start states
``analysis``     the stable stage, power loss by eqs. 14-18, energy audit, engine agreement
``run``          one case from inputs to its output folder, interrupts, provenance
``plotting``     figures from results and CSVs
``studies``      the paper's studies and the resumable study runner
``thermal``      the thermal network and its coupling to the dynamics
``uncertainty``  the uncertainty specification and the sampling analyses
===============  ==============================================================================
"""
