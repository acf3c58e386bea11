"""Which Part files a post-processing tool reads: -dirdata, -filedata, -first, -last, -files.

Spec §4.3 (input group, shared by MeasureTool and ComputeForces). The Mk blocks come from the
folder's ``Part_Head.ibi4`` (what the real tools load first, logs ``LoadData> .../Part_Head.ibi4``)
or, without it, from the case XML given by ``-filexml``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsph.casexml import CaseXml, ParticleBlock, read_casexml
from dsph.constants import TYPE_CODE
from dsph.errors import DsphError
from dsph.files import MkBlock, PartHead, read_part_head

_PART_NAME = re.compile(r"Part_(\d{4,})\.bi4$")


@dataclass
class DataSource:
    """Input options (rows of :func:`dsph.tooloptions.input_rows`); :meth:`parts` lists the files."""

    dirdata: Path | None = None
    filedata: Path | None = None
    filexml: str | None = None
    first: int | None = None
    last: int | None = None
    files: np.ndarray | None = None
    _head: PartHead | None = field(default=None, repr=False)
    _xml: CaseXml | None = field(default=None, repr=False)

    @property
    def folder(self) -> Path:
        """The data folder (that of ``-filedata`` when given)."""
        if self.filedata is not None:
            return self.filedata.parent
        if self.dirdata is None:
            raise DsphError("no input: give -dirdata <folder> or -filedata <file.bi4>")
        return self.dirdata

    def selects(self, cpart: int) -> bool:
        """Whether PART ``cpart`` passes ``-first``, ``-last`` and ``-files``."""
        return ((self.first is None or cpart >= self.first) and (self.last is None or cpart <= self.last)
                and (self.files is None or cpart in self.files))

    def parts(self) -> list[tuple[int, Path]]:
        """(part number, path) of every Part file to process, in part order."""
        if self.filedata is not None:
            if not self.filedata.is_file():
                raise DsphError("Part file not found", file=self.filedata)
            m = _PART_NAME.search(self.filedata.name)
            return [(int(m.group(1)) if m else 0, self.filedata)]
        folder = self.folder
        if not folder.is_dir():
            raise DsphError("data folder not found", file=folder, element="-dirdata")
        found = sorted((int(m.group(1)), p) for p in folder.iterdir()
                       if (m := _PART_NAME.fullmatch(p.name)))
        if not found:
            raise DsphError("no Part_NNNN.bi4 files in the data folder", file=folder,
                            element="-dirdata")
        sel = [(n, p) for n, p in found if self.selects(n)]
        if not sel:
            raise DsphError(f"no Part file matches the part selection (files present: "
                            f"{found[0][0]}..{found[-1][0]})", file=folder)
        return sel

    def head(self) -> PartHead | None:
        """``Part_Head.ibi4`` of the data folder, or None when it is absent."""
        if self._head is None:
            path = self.folder / "Part_Head.ibi4"
            if path.is_file():
                self._head = read_part_head(path)
        return self._head

    def case_xml(self) -> CaseXml | None:
        """The case XML of ``-filexml`` (``AUTO``: the one ``*.xml`` beside the data folder).

        ``AUTO`` without an XML there is accepted, as the real tools do (the Part files suffice).
        """
        if not self.filexml:
            return None
        path = Path(self.filexml)
        if path.name.upper() == "AUTO":
            base = path.parent if str(path.parent) != "." else self.folder.parent
            found = sorted(base.glob("*.xml"))
            if not found:
                return None
            path = found[0]
        if self._xml is None:
            self._xml = read_casexml(path)
        return self._xml

    def blocks(self) -> list[MkBlock | ParticleBlock] | None:
        """The Mk blocks (Part_Head.ibi4, else the case XML), None when neither is there."""
        head = self.head()
        if head is not None:
            return head.blocks
        xml = self.case_xml()
        if xml is None:
            return None
        return list(xml.blocks)

    def mk_types(self) -> dict[int, int]:
        """Type code of every mk of the case."""
        return {b.mk: TYPE_CODE[b.kind.lower()] for b in (self.blocks() or [])}
