"""partvtk: DualSPHysics Part files to VTK / CSV (the PartVTK tool, spec §4.3, :mod:`partvtk.cli`),
the excluded particles of ``PartOut_NNN.obi4`` to VTK / CSV (PartVTKOut, spec §4.8,
:mod:`partvtk.partvtkout`), GenCase's shapes moved with the bodies (BoundaryVTK,
:mod:`partvtk.boundaryvtk`) and the free surface (IsoSurface, :mod:`partvtk.isosurface`).

The pieces it shares with the other post tools live in dsph: option syntax (:mod:`dsph.toolargs`),
the option tables that give every tool its parser and ``-h`` (:mod:`dsph.tooloptions`),
data-folder access (:mod:`dsph.tooldata`), particle filters (:mod:`dsph.toolselect`), variable
derivation (:mod:`dsph.toolvars`) and VTK writing (:mod:`dsph.vtkio`).
"""
