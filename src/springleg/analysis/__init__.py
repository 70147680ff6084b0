"""Analyses over the hybrid-model protocol: return maps, Jacobians, fixed points, continuation."""
