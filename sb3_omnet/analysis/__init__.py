"""Tools for the paper's evidence: visitation and trajectory maps, run folders, result figures."""
