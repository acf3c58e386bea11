"""partvtk: DualSPHysics Part files to VTK / CSV (the PartVTK tool, spec §4.3).

Also home, for now, of the pieces the measuretool package shares with it: the DualSPHysics
option syntax (:mod:`partvtk.args`), particle filters (:mod:`partvtk.selection`), variable
derivation (:mod:`partvtk.variables`) and VTK writing (:mod:`partvtk.vtkout`).
"""
