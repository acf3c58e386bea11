"""measuretool: the MeasureTool (kernel interpolation at points, spec §4.4) and ComputeForces
(fluid force on boundary particles, spec §4.5) tools of DualSPHysics."""
