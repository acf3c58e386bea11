"""dsph: what every pydsph tool shares -- the bi4 container and file models, the Case.xml model,
the execution-parameter table, SPH kernels, cell lists and constants. Tools import dsph, never
each other."""
from dsph.errors import DsphError
from dsph.bi4 import Item, read_bi4, read_list, write_bi4
from dsph.files import (MkBlock, PartData, read_case_bi4, read_float_info, read_motion_ref, read_part,
                        read_part_head, read_part_info, read_part_out)
from dsph.casexml import CaseXml, Constants, read_casexml

__all__ = ["DsphError"]
__all__ += ["Item", "read_bi4", "read_list", "write_bi4"]
__all__ += ["MkBlock", "PartData", "read_case_bi4", "read_float_info", "read_motion_ref", "read_part",
            "read_part_head", "read_part_info", "read_part_out"]
__all__ += ["CaseXml", "Constants", "read_casexml"]
