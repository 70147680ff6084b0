"""Figures (matplotlib, Agg backend); nothing below this layer imports it."""
