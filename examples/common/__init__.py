"""Shared code of the study's case folders (examples/NN_name/run.sh and post.py).

``setvars`` writes a Def file with the study variables set (the templating step of run.sh),
``casedata`` reads what the tools wrote (Case.xml, gauge and tool CSVs, reference tables in
``ref/``), ``slamming`` holds the non-dimensional coefficients of the study, ``smoothing`` the one
smoothing method drawn beside raw curves, ``analysis`` turns a run folder into curves and summary
numbers, ``plots`` draws the figures and writes the tables. ``run_common.sh`` is the shell side.
"""
