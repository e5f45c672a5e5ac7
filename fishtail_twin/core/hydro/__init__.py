"""Unsteady 3D source-doublet panel method (Katz & Plotkin) with a free doublet wake."""
