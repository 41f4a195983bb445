"""Planning methods: ``certified`` (the exact front-end, a fitted C2 spline, its certificate) and
``paper`` (RRT*, dilution, VCT-PSO over Cr), each a folder of its stages."""
