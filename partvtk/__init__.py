"""partvtk: DualSPHysics Part files to VTK / CSV (the PartVTK tool, spec §4.3).

The pieces it shares with the other post tools live in dsph: option syntax (:mod:`dsph.toolargs`),
data-folder access (:mod:`dsph.tooldata`), particle filters (:mod:`dsph.toolselect`), variable
derivation (:mod:`dsph.toolvars`) and VTK writing (:mod:`dsph.vtkio`).
"""
