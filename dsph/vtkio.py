"""VTK outputs of the post-processing tools, written with the ``vtk`` package.

The real tools write legacy binary POLYDATA (fixtures, README "VTK"): ``POINTS n float``,
one vertex cell per point, ``Idp`` as the active ``SCALARS`` and every other array in
``FIELD FieldData``. vtk 9 writes that layout as file version 4.2; :func:`write_legacy` patches the
two header details that differ, so the files are byte-identical to the real ones (checked on
every fixture). ``-savevtp`` (pydsph extra) writes XML ``.vtp`` files plus one ``.pvd`` collection
holding each part's physical time.
"""
from __future__ import annotations

import importlib
import re
from pathlib import Path
from typing import Sequence

import numpy as np
from lxml import etree

from dsph.atomic import atomic_path, write_bytes


class _OnFirstUse:
    """A module imported when first used: the vtk package costs about half a second of start-up,
    which a tool or solver run that writes no VTK file does not pay."""

    def __init__(self, name: str):
        self._name = name

    def __getattr__(self, attr: str):
        return getattr(importlib.import_module(self._name), attr)


vtk = _OnFirstUse("vtk")
numpy_support = _OnFirstUse("vtk.util.numpy_support")

_VTK_ARRAYS = {"u1": "vtkUnsignedCharArray", "u2": "vtkUnsignedShortArray", "u4": "vtkUnsignedIntArray",
               "i2": "vtkShortArray", "i4": "vtkIntArray", "f4": "vtkFloatArray", "f8": "vtkDoubleArray"}


def vtk_array(name: str, data: np.ndarray) -> vtk.vtkDataArray:
    """A named vtk array holding a copy of ``data`` (1 or 3 components)."""
    data = np.ascontiguousarray(data)
    arr = getattr(vtk, _VTK_ARRAYS[data.dtype.str[1:]])()
    arr.SetName(name)
    arr.SetNumberOfComponents(1 if data.ndim == 1 else data.shape[1])
    arr.SetNumberOfTuples(len(data))
    if len(data):
        numpy_support.vtk_to_numpy(arr)[...] = data
    return arr


def points_polydata(pos: np.ndarray, arrays: dict[str, np.ndarray], scalars: str | None = None
                    ) -> vtk.vtkPolyData:
    """Points ``pos`` (float32 or float64, shape (n, 3)) with one vertex each and point arrays.

    ``scalars`` names the array written as the active SCALARS (``Idp`` in DualSPHysics files).
    """
    n = len(pos)
    poly = _polydata(pos, np.arange(n + 1), np.arange(n), "verts")
    pd = poly.GetPointData()
    for name, data in arrays.items():
        pd.AddArray(vtk_array(name, data))
        if name == scalars:
            pd.SetActiveScalars(name)
    return poly


def _polydata(pos: np.ndarray, offsets: np.ndarray, conn: np.ndarray, kind: str) -> vtk.vtkPolyData:
    """Polydata with points ``pos`` and cells of ``kind`` ("verts", "lines", "polys")."""
    pts = vtk.vtkPoints()
    pts.SetData(vtk_array("Points", np.ascontiguousarray(pos)))
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(offsets.astype(np.int64), deep=True),
                  numpy_support.numpy_to_vtkIdTypeArray(conn.astype(np.int64), deep=True))
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    {"verts": poly.SetVerts, "lines": poly.SetLines, "polys": poly.SetPolys}[kind](cells)
    return poly


# Corner order and faces of DualSPHysics' box (fixture PartToe_OnlyPos.vtk): bottom corners
# (x0,y0) (x0,y1) (x1,y1) (x1,y0), then the top ones (x0,y0) (x1,y0) (x1,y1) (x0,y1).
_BOX_CORNERS = np.array([[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0],
                         [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]])
_BOX_FACES = np.array([0, 1, 2, 3, 4, 5, 6, 7, 0, 3, 5, 4, 2, 1, 7, 6, 3, 2, 6, 5, 0, 4, 7, 1])


def box_polydata(pmin: Sequence[float], pmax: Sequence[float]) -> vtk.vtkPolyData:
    """The 8 corners and 6 faces of an axis-aligned box (PartVTK's ``_OnlyPos.vtk``).

    The far corner is ``pmin + (pmax - pmin)`` in float32, as the real file shows
    (z 0.3 is stored as 0.29999995 = -1 + float32(1.3)).
    """
    p0 = np.asarray(pmin, dtype=np.float32)
    size = (np.asarray(pmax, dtype=np.float64) - np.asarray(pmin, dtype=np.float64)).astype(np.float32)
    pos = (p0 + _BOX_CORNERS * size).astype(np.float32)
    return _polydata(pos, np.arange(0, 25, 4), _BOX_FACES, "polys")


def lines_polydata(starts: np.ndarray, ends: np.ndarray, objid: np.ndarray) -> vtk.vtkPolyData:
    """One line per (start, end) with cell arrays ``Id`` (1-based) and ``ObjId`` (``_EtaLinesDef.vtk``)."""
    n = len(starts)
    pos = np.empty((2 * n, 3), dtype=np.float32)
    pos[0::2], pos[1::2] = starts, ends
    poly = _polydata(pos, np.arange(0, 2 * n + 1, 2), np.arange(2 * n), "lines")
    cd = poly.GetCellData()
    cd.AddArray(vtk_array("Id", np.arange(1, n + 1, dtype=np.int32)))
    cd.SetActiveScalars("Id")
    cd.AddArray(vtk_array("ObjId", np.asarray(objid, dtype=np.int32)))
    return poly


def write_legacy(path: str | Path, poly: vtk.vtkPolyData) -> None:
    """Legacy binary VTK laid out byte for byte as the real tools write it, atomically.

    vtk 9 writes the 4.2 layout; the DualSPHysics files differ only in the version line (3.0)
    and in having no blank after the SCALARS type, so both are patched.
    """
    with atomic_path(path) as tmp:
        w = vtk.vtkPolyDataWriter()
        w.SetFileName(str(tmp))
        w.SetFileTypeToBinary()
        w.SetFileVersion(vtk.vtkPolyDataWriter.VTK_LEGACY_READER_VERSION_4_2)
        w.SetInputData(poly)
        if not w.Write():
            raise OSError(f"vtk could not write {path}")
        data = tmp.read_bytes()
        head, sep, rest = data.partition(b"\n")
        data = (b"# vtk DataFile Version 3.0" if head == b"# vtk DataFile Version 4.2" else head) + sep + rest
        tmp.write_bytes(re.sub(rb"(\nSCALARS \S+ \S+) \n", rb"\1\n", data))


def write_vtp(path: str | Path, poly: vtk.vtkPolyData) -> None:
    """XML PolyData (``.vtp``, binary appended), atomically."""
    with atomic_path(path) as tmp:
        w = vtk.vtkXMLPolyDataWriter()
        w.SetFileName(str(tmp))
        w.SetDataModeToAppended()
        w.SetInputData(poly)
        if not w.Write():
            raise OSError(f"vtk could not write {path}")


def write_pvd(path: str | Path, entries: Sequence[tuple[float, str]]) -> None:
    """ParaView collection: one ``DataSet`` per (time, file relative to the .pvd)."""
    root = etree.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = etree.SubElement(root, "Collection")
    for time, name in entries:
        etree.SubElement(coll, "DataSet", timestep=repr(float(time)), group="", part="0", file=name)
    write_bytes(path, etree.tostring(root, xml_declaration=True, encoding="utf-8", pretty_print=True))


def read_polydata(path: str | Path) -> vtk.vtkPolyData:
    """Read a legacy ``.vtk`` or XML ``.vtp`` polydata file."""
    if str(path).endswith(".vtp"):
        r = vtk.vtkXMLPolyDataReader()
    else:
        r = vtk.vtkPolyDataReader()
        r.ReadAllScalarsOn()
        r.ReadAllFieldsOn()
    r.SetFileName(str(path))
    r.Update()
    return r.GetOutput()
