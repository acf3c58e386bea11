"""``floatinginfo``: motion and forces of floating bodies from ``PartFloatInfo.ibi4`` to CSV.

Spec ``bi4-and-tools.md`` §4.6 (command line, columns), §2.5 (PartFloatInfo), §2.7 (PartMotionRef).
"""
