"""
Coefficients and TDGL runs
==========================

Placeholder.
"""

print(1)
