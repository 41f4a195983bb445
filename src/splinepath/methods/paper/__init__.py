"""The paper's method: RRT*, dilution (eq. 4), a spline through shifted knots (eq. 5), penalties
(eqs. 6, 7) and Cr (eq. 8) minimized by VCT-PSO."""
