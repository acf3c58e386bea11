"""pydsph solver: a DualSPHysics 5.4 compatible weakly-compressible SPH solver (numba).

Layout follows the phases of a step: :mod:`solver.neighbours` (cell division),
:mod:`solver.interaction` (the three SPH passes, built from :mod:`dsph.eos`,
:mod:`dsph.momentum`, :mod:`solver.density_diffusion`), :mod:`solver.timestep`,
:mod:`solver.integrators`, :mod:`solver.motion` / :mod:`solver.floating` (bodies),
:mod:`solver.gauges`, and the driver :mod:`solver.simulation` behind :mod:`solver.cli`.
"""
