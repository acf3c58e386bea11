"""Shared post-processing of the study's case folders (examples/NN_name/post.py).

``casedata`` reads what the tools wrote (Case.xml, gauge and tool CSVs, reference data),
``slamming`` holds the non-dimensional coefficients of the study, ``smoothing`` the one smoothing
method drawn beside raw curves, ``plots`` the figure building blocks.
"""
