"""partvtk: DualSPHysics Part files to VTK / CSV (the PartVTK tool, spec §4.3, :mod:`partvtk.cli`),
and the excluded particles of ``PartOut_NNN.obi4`` to VTK / CSV (the PartVTKOut tool, spec §4.8,
:mod:`partvtk.partvtkout`, console script ``partvtkout``).

The pieces it shares with the other post tools live in dsph: option syntax (:mod:`dsph.toolargs`),
data-folder access (:mod:`dsph.tooldata`), particle filters (:mod:`dsph.toolselect`), variable
derivation (:mod:`dsph.toolvars`) and VTK writing (:mod:`dsph.vtkio`).
"""
