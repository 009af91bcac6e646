"""Stage 4 -- post: what a run leaves behind: time series and ParaView frames as they are computed, result
files, plots, stresses, the labels of natural modes. Reads a built scene model (``ancfgen.scene.build``) and the solvers' results.
"""
